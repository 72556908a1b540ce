# Benchmarks (make bench); never part of the timed test suite.
find_package(benchmark REQUIRED)
add_executable(case_bench case_bench.cpp)
target_link_libraries(case_bench PRIVATE fishkit::case fishkit::backend benchmark::benchmark)
target_compile_definitions(case_bench PRIVATE FISHKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(case_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

add_executable(mbd_bench mbd_bench.cpp)
target_link_libraries(mbd_bench PRIVATE fishkit::mbd benchmark::benchmark)
set_target_properties(mbd_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

add_executable(geometry_bench geometry_bench.cpp)
target_link_libraries(geometry_bench PRIVATE fishkit::geometry benchmark::benchmark)
set_target_properties(geometry_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

add_executable(hydro_bench hydro_bench.cpp)
target_link_libraries(hydro_bench PRIVATE fishrun_lib benchmark::benchmark)
target_compile_definitions(hydro_bench PRIVATE FISHKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(hydro_bench fishkit_plugin_hydro)
set_target_properties(hydro_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

add_executable(opt_bench opt_bench.cpp)
target_link_libraries(opt_bench PRIVATE fishopt_lib benchmark::benchmark)
target_compile_definitions(opt_bench PRIVATE FISHKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(opt_bench fishkit_plugin_hydro)
set_target_properties(opt_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

add_executable(ib_bench ib_bench.cpp)
target_link_libraries(ib_bench PRIVATE fishrun_lib benchmark::benchmark)
target_compile_definitions(ib_bench PRIVATE FISHKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(ib_bench fishkit_plugin_ib)
set_target_properties(ib_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
