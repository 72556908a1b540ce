# The ib backend: the solver core (staggered grid, multigrid Poisson, Navier-Stokes step, bodies)
# as a static library the unit tests and validation cases use, and the plugin around it.
find_package(OpenMP REQUIRED COMPONENTS CXX)
add_library(fishkit_ib_core STATIC poisson.cpp fft_poisson.cpp line_transform.cpp flow.cpp)
target_include_directories(fishkit_ib_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${PROJECT_SOURCE_DIR}/plugins/common)
target_link_libraries(fishkit_ib_core PUBLIC OpenMP::OpenMP_CXX)
# FFTW (double precision; its lines transformed on our own OpenMP threads): the direct Poisson
# solver of pressure_solver: fft (fft_poisson.hpp).
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
target_link_libraries(fishkit_ib_core PRIVATE PkgConfig::FFTW3)
set_target_properties(fishkit_ib_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(fishkit_ib_core PRIVATE -O3)
target_sources(fishkit_ib_core PRIVATE body.cpp vti.cpp)
find_package(ZLIB REQUIRED)
target_link_libraries(fishkit_ib_core PUBLIC ZLIB::ZLIB)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
target_link_libraries(fishkit_ib_core PRIVATE Eigen3::Eigen)  # a shape's principal axes (body.cpp)

fishkit_add_plugin(NAME ib SCHEMA ${PROJECT_SOURCE_DIR}/schemas/backends/ib.schema.json SOURCES ib.cpp)
target_link_libraries(fishkit_plugin_ib PRIVATE fishkit_ib_core)
# AVX2 (the top-level FISHKIT_SIMD) for the core only; the plugin's own file, which checks that
# the processor has it before any of the core runs, keeps the baseline instruction set.
if(FISHKIT_IB_AVX2)
  target_compile_options(fishkit_ib_core PRIVATE -mavx2 -mno-fma)
  target_compile_definitions(fishkit_plugin_ib PRIVATE FISHKIT_IB_AVX2=1)
endif()
