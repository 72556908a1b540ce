# What the four commands share: common options, version text, error reporting.
add_library(fishkit_cli STATIC cli.cpp)
target_include_directories(fishkit_cli PUBLIC .)
target_link_libraries(fishkit_cli PUBLIC fishkit::case fishkit::backend CLI11::CLI11 PRIVATE PkgConfig::MUPARSER)
add_dependencies(fishkit_cli fishkit_git_hash)
target_include_directories(fishkit_cli PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(fishkit_cli PRIVATE
  FISHKIT_VERSION="${PROJECT_VERSION}"
  FISHKIT_YAMLCPP_VERSION="${FISHKIT_YAMLCPP_VERSION}" FISHKIT_VALIJSON_VERSION="${FISHKIT_VALIJSON_VERSION}")
