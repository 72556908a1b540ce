cmake_minimum_required(VERSION 3.25)
project(fishkit VERSION 0.1.0 DESCRIPTION "Swimming fish and fin-driven robots: multibody dynamics coupled to hydrodynamics" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(FISHKIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FISHKIT_TESTS "Build the tests" ON)
option(FISHKIT_BENCH "Build the benchmarks" ON)
option(FISHKIT_NATIVE "Optimise for this machine's processor (-O3 -march=native); not portable" OFF)

# The ib solver core's loops in 32-byte vectors (AVX2) where the build machine has them: the same
# answers to the bit as the baseline x86-64 build (-mno-fma: every product is rounded before it is
# added, as there), 10-20 % less time a step on the ib benchmarks (man fishkit-ib). auto: AVX2 if
# this machine runs it (as GROMACS picks its SIMD); avx2: always (a build for another machine);
# none: the baseline instruction set (a build to copy to a processor without AVX2). FISHKIT_NATIVE
# supersedes it.
set(FISHKIT_SIMD auto CACHE STRING "SIMD for the ib solver core: auto, avx2 or none")
set_property(CACHE FISHKIT_SIMD PROPERTY STRINGS auto avx2 none)
if(NOT FISHKIT_SIMD MATCHES "^(auto|avx2|none)$")
  message(FATAL_ERROR "FISHKIT_SIMD is '${FISHKIT_SIMD}', expected auto, avx2 or none")
endif()
set(FISHKIT_IB_AVX2 OFF)
if(NOT FISHKIT_NATIVE AND NOT FISHKIT_SIMD STREQUAL "none")
  include(CheckCXXSourceRuns)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-mavx2 FISHKIT_COMPILER_AVX2)
  if(FISHKIT_COMPILER_AVX2)
    set(CMAKE_REQUIRED_FLAGS -mavx2)
    check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"avx2\") ? 0 : 1; }" FISHKIT_HOST_AVX2)
    unset(CMAKE_REQUIRED_FLAGS)
  endif()
  if(FISHKIT_SIMD STREQUAL "avx2")
    if(NOT FISHKIT_COMPILER_AVX2)
      message(FATAL_ERROR "FISHKIT_SIMD=avx2: the compiler does not take -mavx2 (not an x86-64 target?); use auto or none")
    endif()
    set(FISHKIT_IB_AVX2 ON)
  elseif(FISHKIT_HOST_AVX2)
    set(FISHKIT_IB_AVX2 ON)
  endif()
endif()
message(STATUS "fishkit: the ib solver core with AVX2: ${FISHKIT_IB_AVX2} (FISHKIT_SIMD=${FISHKIT_SIMD})")

add_compile_options(-Wall -Wextra -Wpedantic)
if(FISHKIT_NATIVE)
  add_compile_options(-O3 -march=native)
endif()
if(FISHKIT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # GCC 12 at -O1 with the sanitizers warns falsely inside libstdc++'s <regex> (maybe-uninitialized).
  add_compile_options(-Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
find_path(VALIJSON_INCLUDE_DIR valijson/validator.hpp REQUIRED)

# Versions reported by --version.
execute_process(COMMAND pkg-config --modversion yaml-cpp OUTPUT_VARIABLE FISHKIT_YAMLCPP_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND dpkg-query -W "-f=\${Version}" libvalijson-dev OUTPUT_VARIABLE FISHKIT_VALIJSON_VERSION ERROR_QUIET)
if(NOT FISHKIT_VALIJSON_VERSION)
  set(FISHKIT_VALIJSON_VERSION "unknown")
endif()
# The commit the commands name (--version, each run's meta.json): taken at every build, not at
# configure time (cmake/git_hash.cmake).
set(FISHKIT_GIT_HASH_HEADER ${CMAKE_BINARY_DIR}/generated/fishkit_git_hash.hpp)
add_custom_target(fishkit_git_hash
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_SOURCE_DIR} -DOUT=${FISHKIT_GIT_HASH_HEADER} -P ${CMAKE_SOURCE_DIR}/cmake/git_hash.cmake
  BYPRODUCTS ${FISHKIT_GIT_HASH_HEADER}
  COMMENT "Stamping the git commit"
  VERBATIM)

# Where plugins are found: the build folder, then the install folder (see libs/backend).
set(FISHKIT_BUILD_PLUGIN_DIR ${CMAKE_BINARY_DIR}/lib/fishkit/plugins)
set(FISHKIT_INSTALL_PLUGIN_DIR ${CMAKE_INSTALL_PREFIX}/lib/fishkit/plugins)
set(FISHKIT_INSTALL_SCHEMA_DIR ${CMAKE_INSTALL_FULL_DATADIR}/fishkit/schemas)
set(FISHKIT_SOURCE_SCHEMA_DIR ${CMAKE_SOURCE_DIR}/schemas)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(FishkitPlugin)

add_subdirectory(libs/backend)
add_subdirectory(libs/case)
add_subdirectory(libs/geometry)
add_subdirectory(libs/kinematics)
add_subdirectory(libs/mbd)
add_subdirectory(libs/fsi)
add_subdirectory(libs/post)
add_subdirectory(libs/opt)
add_subdirectory(plugins/vacuum)
add_subdirectory(plugins/analytic)
add_subdirectory(plugins/hydro)
add_subdirectory(plugins/ib)
add_subdirectory(apps)

if(FISHKIT_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FISHKIT_BENCH)
  add_subdirectory(bench)
endif()

# Under the sanitizers the case language, the command-line layers and post-processing (heavy to
# compile, light to run) are built at -O0; the numerical cores (mbd, fsi, geometry,
# kinematics, the backends) keep -O1. With ASan, -O1 costs 1.5-2.5x the compile time of -O0
# (schema.cpp 65 s against 26 s), and these targets hold most of the build.
if(FISHKIT_SANITIZE)
  set(light fishkit_case fishkit_cli fishkit_backend fishkit_opt fishkit_post
      fishrun_lib fishmesh_lib fishpost_lib fishopt_lib)
  if(FISHKIT_TESTS)
    list(APPEND light ib_check ib_cavity)  # not unit_tests: Eigen inlined into tests runs 4x slower at -O0
  endif()
  foreach(t ${light})
    target_compile_options(${t} PRIVATE -O0)
  endforeach()
endif()

install(DIRECTORY schemas/ DESTINATION ${CMAKE_INSTALL_DATADIR}/fishkit/schemas)
install(DIRECTORY man/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 FILES_MATCHING PATTERN "*.1")
install(DIRECTORY man/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man5 FILES_MATCHING PATTERN "*.5")
install(DIRECTORY man/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man7 FILES_MATCHING PATTERN "*.7")
