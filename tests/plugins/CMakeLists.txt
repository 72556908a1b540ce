# Test-only plugins, in <build>/tests/plugins (never installed, never on the default search path).
fishkit_add_plugin(NAME abi_mismatch SCHEMA ${PROJECT_SOURCE_DIR}/schemas/backends/vacuum.schema.json
                   SOURCES abi_mismatch.cpp OUTPUT_DIR ${CMAKE_BINARY_DIR}/tests/plugins NO_INSTALL)
fishkit_add_plugin(NAME probe SCHEMA ${PROJECT_SOURCE_DIR}/schemas/backends/vacuum.schema.json
                   SOURCES probe.cpp OUTPUT_DIR ${CMAKE_BINARY_DIR}/tests/plugins NO_INSTALL)
fishkit_add_plugin(NAME nan SCHEMA ${CMAKE_CURRENT_SOURCE_DIR}/nan.schema.json
                   SOURCES nan.cpp OUTPUT_DIR ${CMAKE_BINARY_DIR}/tests/plugins NO_INSTALL)
target_link_libraries(fishkit_plugin_nan PRIVATE nlohmann_json::nlohmann_json)
fishkit_add_plugin(NAME optimum SCHEMA ${CMAKE_CURRENT_SOURCE_DIR}/optimum.schema.json
                   SOURCES optimum.cpp OUTPUT_DIR ${CMAKE_BINARY_DIR}/tests/plugins NO_INSTALL)
find_package(OpenMP REQUIRED COMPONENTS CXX)
target_link_libraries(fishkit_plugin_optimum PRIVATE nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
