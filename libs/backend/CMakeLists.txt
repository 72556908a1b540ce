add_library(fishkit_backend src/loader.cpp)
add_library(fishkit::backend ALIAS fishkit_backend)
target_include_directories(fishkit_backend PUBLIC include)
target_link_libraries(fishkit_backend PUBLIC nlohmann_json::nlohmann_json PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(fishkit_backend PRIVATE
  FISHKIT_BUILD_PLUGIN_DIR="${FISHKIT_BUILD_PLUGIN_DIR}"
  FISHKIT_INSTALL_PLUGIN_DIR="${FISHKIT_INSTALL_PLUGIN_DIR}")
install(FILES include/fish/backend.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fish)
