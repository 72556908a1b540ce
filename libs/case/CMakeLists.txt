# The case language: YAML -> JSON (with source marks) -> schema -> typed Case.
set(schema ${PROJECT_SOURCE_DIR}/schemas/case.schema.json)
set(gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(READ ${schema} schema_text)
file(WRITE ${gen}/case_schema_text.h.in
  "/* generated from schemas/case.schema.json */\nstatic const char fishkit_case_schema_text[] = R\"fishkit(${schema_text})fishkit\";\n")
configure_file(${gen}/case_schema_text.h.in ${gen}/case_schema_text.h COPYONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${schema})

add_library(fishkit_case src/diagnostic.cpp src/document.cpp src/expression.cpp src/schema.cpp src/case.cpp)
add_library(fishkit::case ALIAS fishkit_case)
target_include_directories(fishkit_case PUBLIC include PRIVATE ${gen} ${VALIJSON_INCLUDE_DIR})
target_link_libraries(fishkit_case PUBLIC nlohmann_json::nlohmann_json PRIVATE yaml-cpp PkgConfig::MUPARSER)
