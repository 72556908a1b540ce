include(FishkitEmbed)

# fishkit_add_plugin(NAME name SCHEMA file.json SOURCES a.cpp ... [OUTPUT_DIR dir] [NO_INSTALL])
# Builds a backend plugin fishkit_<name>.so. The schema file is embedded in the plugin as the
# string constant fishkit_plugin_config_schema (header fishkit_plugin_schema.h).
function(fishkit_add_plugin)
  cmake_parse_arguments(P "NO_INSTALL" "NAME;SCHEMA;OUTPUT_DIR" "SOURCES" ${ARGN})
  if(NOT P_OUTPUT_DIR)
    set(P_OUTPUT_DIR ${FISHKIT_BUILD_PLUGIN_DIR})
  endif()
  set(gen ${CMAKE_CURRENT_BINARY_DIR}/generated_${P_NAME})
  fishkit_embed_text(FILE ${P_SCHEMA} VARIABLE fishkit_plugin_config_schema HEADER ${gen}/fishkit_plugin_schema.h)
  set(target fishkit_plugin_${P_NAME})
  add_library(${target} MODULE ${P_SOURCES})
  target_include_directories(${target} PRIVATE ${gen})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/libs/backend/include ${PROJECT_SOURCE_DIR}/libs/geometry/include
    ${PROJECT_SOURCE_DIR}/plugins/common)
  target_link_libraries(${target} PRIVATE nlohmann_json::nlohmann_json)
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME fishkit_${P_NAME}
    LIBRARY_OUTPUT_DIRECTORY ${P_OUTPUT_DIR} CXX_VISIBILITY_PRESET hidden C_VISIBILITY_PRESET hidden)
  if(NOT P_NO_INSTALL)
    # lib/ (not LIBDIR): the commands also look in <exe>/../lib/fishkit/plugins
    install(TARGETS ${target} LIBRARY DESTINATION lib/fishkit/plugins)
  endif()
endfunction()
