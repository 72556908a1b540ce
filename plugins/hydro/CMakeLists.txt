find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
fishkit_add_plugin(NAME hydro SCHEMA ${PROJECT_SOURCE_DIR}/schemas/backends/hydro.schema.json
                   SOURCES hydro.cpp ellipsoid.cpp slender.cpp blade.cpp)
target_link_libraries(fishkit_plugin_hydro PRIVATE Eigen3::Eigen)
target_link_libraries(fishkit_plugin_hydro PRIVATE OpenMP::OpenMP_CXX)  # the blade panels (blade.cpp)
