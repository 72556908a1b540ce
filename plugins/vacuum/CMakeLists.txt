fishkit_add_plugin(NAME vacuum SCHEMA ${PROJECT_SOURCE_DIR}/schemas/backends/vacuum.schema.json
                   SOURCES vacuum.cpp)
