find_package(GTest REQUIRED)
find_package(ZLIB REQUIRED)
include(GoogleTest)
add_subdirectory(plugins)

# Unit tests: one file per source file they test (tests/unit/<lib>_<source>_test.cpp).
file(GLOB unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*_test.cpp)
add_executable(unit_tests ${unit_sources})
target_link_libraries(unit_tests PRIVATE fishrun_lib fishmesh_lib fishpost_lib fishopt_lib fishkit_cli fishkit_mbd fishkit_kinematics fishkit_fsi fishkit_geometry fishkit_post fishkit_opt fishkit_ib_core GTest::gtest_main
  ZLIB::ZLIB ${OPENCV_core_LIBRARY} ${OPENCV_imgcodecs_LIBRARY})
target_include_directories(unit_tests SYSTEM PRIVATE ${OPENCV_INCLUDE_DIR})
target_include_directories(unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/plugins/common)  # plugin_point_vtp_test
target_include_directories(unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/validate)  # exact_flow.hpp (ib_flow_test)
target_compile_definitions(unit_tests PRIVATE
  FISHKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FISHKIT_TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/plugins")
add_dependencies(unit_tests fishkit_plugin_vacuum fishkit_plugin_analytic fishkit_plugin_hydro fishkit_plugin_ib fishkit_plugin_abi_mismatch fishkit_plugin_probe fishkit_plugin_nan fishkit_plugin_optimum)
# ctest runs two tests at once on two cores: one OpenMP thread each (the ib backend's loops).
# Under the sanitizers the long physics runs stay out (each 20-35 s there; they run in the release
# build): the coupling at five density ratios, the articulated swimmer at four, the weighted eel,
# the periodic-box conservation run and the optimiser's constraint study. Their code paths run
# under the sanitizers in the shorter tests beside them (IbCoupling.PlainExplicitCouplingDiverges...,
# IbBackend.*, Optimise.FindsTheKnownOptimum...).
set(unit_filter "*")
if(FISHKIT_SANITIZE)
  set(unit_filter "-IbCoupling.StabilisedExplicitCouplingHoldsFromHalfToTenTimesTheFluidsDensity:IbCoupling.AnArticulatedSwimmerHoldsFromHalfToTenTimesTheFluidsDensity:IbCoupling.TheTreesAddedMassHoldsTheEelWithTheWeightedProjection:IbCoupling.ASwimmerInAPeriodicBoxKeepsTheTotalMomentum:Optimise.ConstraintsAreRespected")
endif()
gtest_discover_tests(unit_tests TEST_FILTER "${unit_filter}"
                     PROPERTIES LABELS unit ENVIRONMENT OMP_NUM_THREADS=1 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

set(golden_env FISHKIT_SOURCE=${PROJECT_SOURCE_DIR} FISHKIT_BUILD=${CMAKE_BINARY_DIR} OMP_NUM_THREADS=1)

# Malformed cases: fishrun --check must exit 2 with the message stored beside each.
file(GLOB bad_cases CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cases/bad/*.yaml)
foreach(f ${bad_cases})
  get_filename_component(n ${f} NAME_WE)
  add_test(NAME bad_case.${n} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cases/check-bad-case ${f})
  set_tests_properties(bad_case.${n} PROPERTIES LABELS golden ENVIRONMENT "${golden_env}")
endforeach()

# Golden CLI tests: command, exit code, stdout/stderr/files vs stored expectations.
file(GLOB_RECURSE golden_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/golden/*.golden)
foreach(f ${golden_files})
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR}/golden ${f})
  string(REPLACE "/" "." n ${rel})
  string(REPLACE ".golden" "" n ${n})
  add_test(NAME golden.${n} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/golden/run-golden ${f})
  set_tests_properties(golden.${n} PROPERTIES LABELS golden ENVIRONMENT "${golden_env}")
endforeach()

# Kill-and-resume: runs stopped at random instants (kill -9, SIGTERM, SIGINT, SIGHUP) and resumed write the
# same bytes as an uninterrupted run. A stateful backend with fields and implicit coupling, and a
# deforming case with surfaces.
# Under the sanitizers a quarter (light cylinder) and half (pufferfish) of the steps, checkpoints
# as dense: each is seven runs of the case, 130 s and 115 s there at full length.
if(FISHKIT_SANITIZE)
  set(light_cylinder_span --steps 12500 -s output.surfaces_every=3125)
  set(pufferfish_span --steps 400 -s output.surfaces_every=100 -s output.checkpoint_every=20)
else()
  set(light_cylinder_span -s output.surfaces_every=12500)
  set(pufferfish_span --steps 800 -s output.surfaces_every=200 -s output.checkpoint_every=40)
endif()
add_test(NAME resume.light_cylinder COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/resume/kill-and-resume examples/light-cylinder/case.yaml
         -s time.dt=4e-5 -s coupling.tolerance=1e-8 -s output.series_every=50 -s output.fields_every=1000
         -s output.checkpoint_every=250 ${light_cylinder_span})
add_test(NAME resume.pufferfish_flexible COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/resume/kill-and-resume examples/pufferfish-flexible/case.yaml
         -s output.series_every=5 ${pufferfish_span})
# fishopt stopped by SIGINT, SIGTERM, SIGHUP or SIGKILL at random instants and resumed journals the
# uninterrupted study's points in its order (the test study: 200 evaluations of about 7 ms; 60
# under the sanitizers, where each takes 50-170 ms).
if(FISHKIT_SANITIZE)
  set(fishopt_evaluations 60)
else()
  set(fishopt_evaluations 200)
endif()
add_test(NAME resume.fishopt_optimum COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/resume/signal-and-resume-opt tests/data/opt/optimum.study.yaml
         -s algorithm.name=GN_DIRECT_L -s algorithm.xtol_rel=0 -s budget.evaluations=${fishopt_evaluations})
set_tests_properties(resume.light_cylinder resume.pufferfish_flexible resume.fishopt_optimum PROPERTIES LABELS golden ENVIRONMENT "${golden_env}")

# Every example is also a test: it validates as shipped, and its first 200 steps run, on its own
# backend and on hydro.
# (Under the sanitizers 20 steps: the Navier-Stokes examples' full grids would take minutes.)
if(FISHKIT_SANITIZE)
  set(example_steps 20)
else()
  set(example_steps 200)
endif()
file(GLOB example_cases CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/*/case.yaml)
foreach(f ${example_cases})
  get_filename_component(d ${f} DIRECTORY)
  get_filename_component(n ${d} NAME)
  add_test(NAME example.${n}.check COMMAND fishrun --check -q ${f})
  set_tests_properties(example.${n}.check PROPERTIES LABELS golden)
  add_test(NAME example.${n}.run COMMAND fishrun -q ${f} -o ${CMAKE_CURRENT_BINARY_DIR}/example-runs/${n} --force --steps ${example_steps})
  set_tests_properties(example.${n}.run PROPERTIES LABELS golden ENVIRONMENT OMP_NUM_THREADS=1)
  add_test(NAME example.${n}.hydro COMMAND fishrun -q ${f} --backend hydro -o ${CMAKE_CURRENT_BINARY_DIR}/example-runs/${n}-hydro --force --steps 200)
  set_tests_properties(example.${n}.hydro PROPERTIES LABELS golden FIXTURES_SETUP example.${n}.hydro)
  # fishpost on that run folder: the summary and a plot (fewer steps than a period: it says so).
  set(run ${CMAKE_CURRENT_BINARY_DIR}/example-runs/${n}-hydro)
  add_test(NAME example.${n}.post COMMAND sh -c "fishpost -q \"$1\" summary >/dev/null && fishpost -q \"$1\" plot speed forces power && test -s \"$1/post/plot-speed+forces+power.png\"" sh ${run})
  set_tests_properties(example.${n}.post PROPERTIES LABELS golden FIXTURES_REQUIRED example.${n}.hydro
    ENVIRONMENT "PATH=${CMAKE_BINARY_DIR}/bin:$ENV{PATH}")
endforeach()

# Every study is a test too: a few evaluations of 2 cycles each, on 2 starts, to best.yaml; its
# constraints dropped (their bounds are the study's own window's, e.g. a speed over periods 8-10,
# which 2 cycles from rest cannot meet, and fishopt fails a study with no feasible evaluation).
file(GLOB example_studies CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/*/study.yaml)
foreach(f ${example_studies})
  get_filename_component(d ${f} DIRECTORY)
  get_filename_component(n ${d} NAME)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/example-runs/${n}-study)
  add_test(NAME example.${n}.study COMMAND sh -c "fishopt -q \"$1\" -o \"$2\" --force -s budget.evaluations=4 -s algorithm.starts=2 -s run.cycles=2 -s run.average=1 -s \"constraints=[]\" >/dev/null && fishrun --check \"$2/best.yaml\"" sh ${f} ${out})
  set_tests_properties(example.${n}.study PROPERTIES LABELS golden ENVIRONMENT "PATH=${CMAKE_BINARY_DIR}/bin:$ENV{PATH}")
endforeach()

# Validation (make validate, never in make test): each writes its entries for
# build/validation/report.json (scripts/validation-report).
add_executable(ib_cavity validate/ib_cavity.cpp)
target_link_libraries(ib_cavity PRIVATE fishkit_ib_core nlohmann_json::nlohmann_json)
add_test(NAME validate.ib.cavity_re100 COMMAND ib_cavity 100 64 0.02 ${CMAKE_BINARY_DIR}/validation/ib_cavity_re100.json)
add_test(NAME validate.ib.cavity_re1000 COMMAND ib_cavity 1000 128 0.02 ${CMAKE_BINARY_DIR}/validation/ib_cavity_re1000.json)
set_tests_properties(validate.ib.cavity_re100 validate.ib.cavity_re1000 PROPERTIES LABELS validate)
add_executable(ib_taylor_green validate/ib_taylor_green.cpp)
target_link_libraries(ib_taylor_green PRIVATE fishkit_ib_core nlohmann_json::nlohmann_json)
add_test(NAME validate.ib.taylor_green COMMAND ib_taylor_green ${CMAKE_BINARY_DIR}/validation/ib_taylor_green.json)
set_tests_properties(validate.ib.taylor_green PROPERTIES LABELS validate)

# The ib cases run through fishrun (tests/validate/ib/<name>.yaml, the references in each file's
# header), checked by ib_check: KIND COLUMN SCALE FROM LOW HIGH QUANTITY per check.
add_executable(ib_check validate/ib_check.cpp)
target_link_libraries(ib_check PRIVATE fishkit_post nlohmann_json::nlohmann_json)
function(fishkit_ib_validation name source)
  cmake_parse_arguments(V "" "AFTER;CASE" "" ${ARGN})
  if(NOT V_CASE)
    set(V_CASE ${CMAKE_CURRENT_SOURCE_DIR}/validate/ib/${name}.yaml)
  endif()
  add_test(NAME validate.ib.${name} COMMAND ${PROJECT_SOURCE_DIR}/scripts/ib-validation $<TARGET_FILE:fishrun> $<TARGET_FILE:ib_check>
    ${V_CASE} ${CMAKE_BINARY_DIR}/validation/runs/${name}
    ${CMAKE_BINARY_DIR}/validation/ib_${name}.json ${name} ${source} ${V_UNPARSED_ARGUMENTS})
  set_tests_properties(validate.ib.${name} PROPERTIES LABELS validate)
  if(V_AFTER)
    set_tests_properties(validate.ib.${name} PROPERTIES DEPENDS validate.ib.${V_AFTER})
  endif()
endfunction()
set(vruns ${CMAKE_BINARY_DIR}/validation/runs)
fishkit_ib_validation(dfg-2d-1 "Schaefer-Turek-1996-Table-4"
  mean cylinder.Fx 500 9 5.57 5.59 c_D
  mean cylinder.Fy 500 9 0.0104 0.0110 c_L
  psurface "0.15,0.2,-1,0|0.25,0.2,1,0" 1 0 0.1172 0.1176 delta_p)
# A held body's forces read at one position carry a grid error periodic in the body's position
# within a cell, which the mean over the positions cancels (ib_check subcell, the quantity's own
# change over the cell taken out by the line through the first and last, a cell apart). So the
# DFG cylinders also run at D / h = 31.2 moved over one cell in N steps along an axis: NAME-AXIS-k,
# k = 1..N, no checks of their own, then NAME-over-AXIS at k = 0 reads them and checks the means.
# AT: the cylinder's coordinate along AXIS at k = 0..N (the other one OTHER); SETS: fishrun -s
# overrides for every run; CHECKS: ib_check checks, @RUNS@ standing for "|RUN_1|...|RUN_N".
function(fishkit_over_cell name source case axis other)
  cmake_parse_arguments(O "" "" "AT;SETS;CHECKS" ${ARGN})
  set(runs "")
  set(after "")
  set(k 0)
  foreach(v ${O_AT})
    if(axis STREQUAL x)
      set(at "${v}, ${other}")
    else()
      set(at "${other}, ${v}")
    endif()
    set(sets ${O_SETS} -s "reference.initial.position=[${at}, 0]")
    if(k EQUAL 0)
      set(first_sets ${sets})
    else()
      fishkit_ib_validation(${name}-${axis}-${k} "none" CASE ${case} ${after} ${sets})
      set(after AFTER ${name}-${axis}-${k})
      string(APPEND runs "|${vruns}/${name}-${axis}-${k}")
    endif()
    math(EXPR k "${k} + 1")
  endforeach()
  string(REPLACE "@RUNS@" "${runs}" checks "${O_CHECKS}")
  fishkit_ib_validation(${name}-over-${axis} ${source} CASE ${case} ${after} ${first_sets} ${checks})
endfunction()
# 2D-1 in eighths of a cell (h = 0.41 / 128), along y, then along x. Measured 2026-12-25: moved in
# y, c_L's periodic part is +-0.012 at this grid (more than c_L itself) and c_D's +-0.006; moved
# in x, a tenth of those, but delta p's is +-0.0005 (a swing 2.5 times the interval's width). So
# c_D and c_L are averaged over the heights, delta p over the x positions (its points move with
# the cylinder). Figures at D / h = 62.4 too, and quarter cells against eighths:
# tests/validate/ib/dfg-2d-1.yaml.
set(dfg1 ${CMAKE_CURRENT_SOURCE_DIR}/validate/ib/dfg-2d-1.yaml)
set(dfg1_at 0.2 0.200400390625 0.20080078125 0.201201171875 0.2016015625 0.202001953125 0.20240234375 0.202802734375 0.203203125)
set(dfg1_sets -s backends.ib.cell_size=0.003203125 -s "backends.ib.cells=[704, 128]" -s output.fields_every=1000)
fishkit_over_cell(dfg-2d-1 "Schaefer-Turek-1996-Table-4" ${dfg1} y 0.2 AT ${dfg1_at} SETS ${dfg1_sets} CHECKS
  subcell:mean "cylinder.Fx@RUNS@" 500 9 5.57 5.59 c_D_over_cell
  subcell:mean "cylinder.Fy@RUNS@" 500 9 0.0104 0.0110 c_L_over_cell)
fishkit_over_cell(dfg-2d-1 "Schaefer-Turek-1996-Table-4" ${dfg1} x 0.2 AT ${dfg1_at} SETS ${dfg1_sets} CHECKS
  subcell:psurface "0.15,0.2,-1,0|0.25,0.2,1,0@RUNS@" 1 0 0.1172 0.1176 delta_p_over_cell)
# 2D-2 also at D / h = 15.6 (no checks of its own) for the first-order extrapolation of each
# quantity from the two grids.
set(dfg2 ${CMAKE_CURRENT_SOURCE_DIR}/validate/ib/dfg-2d-2.yaml)
fishkit_ib_validation(dfg-2d-2-coarse "none" CASE ${dfg2} -s backends.ib.cell_size=0.00640625 -s "backends.ib.cells=[352, 64]")
fishkit_ib_validation(dfg-2d-2 "Schaefer-Turek-1996-Table-4" AFTER dfg-2d-2-coarse
  max cylinder.Fx 20 5 3.22 3.24 c_D_max
  max cylinder.Fy 20 5 0.99 1.01 c_L_max
  strouhal cylinder.Fy 0.1 5 0.295 0.305 St
  richardson:max "cylinder.Fx|${vruns}/dfg-2d-2-coarse|2|1" 20 5 3.22 3.24 c_D_max_extrapolated
  richardson:max "cylinder.Fy|${vruns}/dfg-2d-2-coarse|2|1" 20 5 0.99 1.01 c_L_max_extrapolated
  richardson:strouhal "cylinder.Fy|${vruns}/dfg-2d-2-coarse|2|1" 0.1 5 0.295 0.305 St_extrapolated)
# 2D-2 (its own grid, D / h = 31.2) in quarter cells along y: measured 2026-12-25, c_L,max's
# periodic part is +-0.034 (three times the interval's half width; the case as placed reads 1.0044,
# its mean over the cell is 0.9736), c_D,max's +-0.022; quarters give the eighths' means to 0.05 %
# (tests/validate/ib/dfg-2d-2.yaml).
fishkit_over_cell(dfg-2d-2 "Schaefer-Turek-1996-Table-4" ${dfg2} y 0.2 AT 0.2 0.20080078125 0.2016015625 0.20240234375 0.203203125 CHECKS
  subcell:max "cylinder.Fx@RUNS@" 20 5 3.22 3.24 c_D_max_over_cell
  subcell:max "cylinder.Fy@RUNS@" 20 5 0.99 1.01 c_L_max_over_cell
  subcell:strouhal "cylinder.Fy@RUNS@" 0.1 5 0.295 0.305 St_over_cell)
# The unconfined cylinder also at D / h = 8 and 12 (no checks of their own), for Richardson's
# extrapolation of St and C_D with the order the three grids show (ib_check.cpp): an estimate of
# the grid-converged value, reported beside the D / h = 16 figures, which stay checks of their own.
set(re100 ${CMAKE_CURRENT_SOURCE_DIR}/validate/ib/cylinder-re100.yaml)
fishkit_ib_validation(cylinder-re100-h8 "none" CASE ${re100} -s backends.ib.cell_size=0.125 -s "backends.ib.cells=[384, 384]")
fishkit_ib_validation(cylinder-re100-h12 "none" CASE ${re100} AFTER cylinder-re100-h8
  -s backends.ib.cell_size=0.0833333333333333333 -s "backends.ib.cells=[576, 576]")
set(re100_grids "${vruns}/cylinder-re100-h12|${vruns}/cylinder-re100-h8|0.0625|0.0833333333333333333|0.125")
fishkit_ib_validation(cylinder-re100 "Williamson-1996,Park-Kwon-Choi-1998,Henderson-1995" AFTER cylinder-re100-h12
  strouhal cylinder.Fy 1 80 0.160 0.170 St
  mean cylinder.Fx 2 80 1.30 1.40 C_D
  richardson3:strouhal "cylinder.Fy|${re100_grids}" 1 80 0.160 0.170 St_extrapolated
  richardson3:mean "cylinder.Fx|${re100_grids}" 2 80 1.30 1.40 C_D_extrapolated)
fishkit_ib_validation(cylinder-re40-fixed "Tritton-1959,Dennis-Chang-1970,Fornberg-1980"
  mean cylinder.Fx 2 15 1.48 1.62 C_D)
# The same case run on to t = 80, its drag settled (falling 1e-4 per five units by then): the
# steady figure the references give, over t = 75-80.
fishkit_ib_validation(cylinder-re40-steady "Tritton-1959,Dennis-Chang-1970,Fornberg-1980"
  CASE ${CMAKE_CURRENT_SOURCE_DIR}/validate/ib/cylinder-re40-fixed.yaml -s time.end=80
  mean cylinder.Fx 2 75 1.48 1.62 C_D)
fishkit_ib_validation(cylinder-re40-towed "Galilean:cylinder-re40-fixed" AFTER cylinder-re40-fixed
  ratio "cylinder.Fx|${vruns}/cylinder-re40-fixed|cylinder.Fx" 1 15 0.97 1.03 drag_over_fixed)
fishkit_ib_validation(cylinder-re40-following "Galilean:cylinder-re40-fixed" AFTER cylinder-re40-fixed
  ratio "cylinder.Fx|${vruns}/cylinder-re40-fixed|cylinder.Fx" 1 15 0.97 1.03 drag_over_fixed)
fishkit_ib_validation(oscillating-cylinder "Duetsch-Durst-Becker-Lienhart-1998"
  morison_drag "cylinder.Fx|ref.vx|1" 1 5 1.99 2.19 C_d
  morison_inertia "cylinder.Fx|ref.vx|1" 1 5 1.38 1.52 C_i)
fishkit_ib_validation(sphere-re100 "Johnson-Patel-1999-Table-1,Fornberg-1988"
  mean sphere.Fx 2.546479089 25 1.05 1.13 C_D)
# The sphere at D / h = 20 to t = 15 (the drag is steady there to 0.1 %), and the two grids'
# first-order extrapolation over t = 12-15.
fishkit_ib_validation(sphere-re100-fine "Johnson-Patel-1999-Table-1,Fornberg-1988" AFTER sphere-re100
  CASE ${CMAKE_CURRENT_SOURCE_DIR}/validate/ib/sphere-re100.yaml
  -s backends.ib.cell_size=0.05 -s "backends.ib.cells=[288, 224, 224]" -s time.end=15
  mean sphere.Fx 2.546479089 12:15 1.05 1.13 C_D
  richardson:mean "sphere.Fx|${vruns}/sphere-re100|2|1" 2.546479089 12:15 1.05 1.13 C_D_extrapolated)

# Self-propelled swimmers on ib (issue 8): the examples as shipped, the eel also on a coarser and
# a finer grid. Carling et al. (1998): mean speed 0.77 x the wave speed l/T, within 10 % (the
# issue's bar), over the last 3 of 10 periods (t >= 8.4 s; SCALE T/l = 15); in the ramp period
# no forward motion (thesis Fig. 4.8; the case holds x up to T, so this checks the hold and the
# release: |U| / (l/T) below 1e-9 up to t = 1.18 s, one series interval short of T, where a window
# ending at T would interpolate towards the first row after the release; the next period's mean
# speed positive). Three-link (thesis
# Fig. 4.3, Eldredge 2008): alpha between about -0.8 and 0.2 rad (+-0.1), mean U > 0, mean V < 0.
# Passive flapping (thesis Sec. 4.2, Toomey and Eldredge 2008): the included angle within +-10 deg
# over the first two cycles.
set(eel ${PROJECT_SOURCE_DIR}/examples/carling-eel/case.yaml)
foreach(grid "h1500;0.0015;320, 128" "h750;0.00075;640, 256" "h375;0.000375;1280, 512")
  list(GET grid 0 tag)
  list(GET grid 1 h)
  list(GET grid 2 cells)
  set(extrapolated "")
  if(tag STREQUAL "h375")  # the finest grid: also the extrapolation from the three, order observed
    set(extrapolated AFTER carling-eel-h750 "richardson3:mean"
      "ref.vx|${vruns}/carling-eel-h750|${vruns}/carling-eel-h1500|0.000375|0.00075|0.0015" 15 8.4 0.693 0.847 U_over_wave_speed_extrapolated)
  endif()
  fishkit_ib_validation(carling-eel-${tag} "Carling-Reichert-Girard-1998" CASE ${eel}
    -s backends.ib.cell_size=${h} -s "backends.ib.cells=[${cells}]" ${extrapolated}
    mean ref.vx 15 8.4 0.693 0.847 U_over_wave_speed
    max ref.vx 15 0:1.18 -1e-9 1e-9 U_max_ramp_period
    min ref.vx 15 0:1.18 -1e-9 1e-9 U_min_ramp_period
    mean ref.vx 15 1.2:2.4 0 1e9 U_second_period)
endforeach()
fishkit_ib_validation(three-link "Eldredge-2008,thesis-Fig-4.3" CASE ${PROJECT_SOURCE_DIR}/examples/three-link/case.yaml
  min yaw:ref 1 0 -0.9 -0.7 alpha_min
  max yaw:ref 1 0 0.1 0.3 alpha_max
  mean ref.vx 1 0 0 1e9 mean_U
  mean ref.vy 1 0 -1e9 0 mean_V)
# Conservation (issue 8): the three-link swimmer in a 6.4 a box periodic on both axes (h = a/40,
# 2 periods), nothing outside acting: the fluid's momentum outside the bodies and the swimmer's
# must keep the swimmer's initial one (the fluid starts at rest, the hinges already turning).
# Implicit coupling and the example's own explicit coupling with the added-mass stabilisation,
# which exchanges the same momentum a step late (so one step's impulse is in flight at any frame;
# large over the impulsive start). The bound, 3 % of |P_s(0)|, is the unit test's
# (IbCoupling.ASwimmerInAPeriodicBoxKeepsTheTotalMomentum).
set(periodic_three_link -s "backends.ib.cells=[256, 256]" -s "backends.ib.origin=[-3.2, -3.2, 0]"
    -s "backends.ib.boundaries={x: [periodic, periodic], y: [periodic, periodic]}" -s "backends.ib.fields=[velocity, mask]"
    -s output.fields_every=50)
fishkit_ib_validation(conservation-implicit "momentum-conservation,bound-ours-3%" CASE ${PROJECT_SOURCE_DIR}/examples/three-link/case.yaml
  ${periodic_three_link} -s "coupling={scheme: implicit, tolerance: 1.0e-6}"
  momentum velocity 1 0.1 0 0.03 momentum_departure)
fishkit_ib_validation(conservation-explicit "momentum-conservation,bound-ours-3%" CASE ${PROJECT_SOURCE_DIR}/examples/three-link/case.yaml
  ${periodic_three_link}
  momentum velocity 1 0.1 0 0.03 momentum_departure)
fishkit_ib_validation(passive-flapping "Toomey-Eldredge-2008,thesis-Sec-4.2" CASE ${PROJECT_SOURCE_DIR}/examples/passive-flapping/case.yaml
  min hinge.angle 57.29577951 0 -10 10 theta_min_deg
  max hinge.angle 57.29577951 0 -10 10 theta_max_deg)
# The C_x = 2 F_x / (rho f^2 c^3) history of the two wings over the two cycles (thesis Fig. 4.21
# shows it; no values to check against): build/validation/passive-flapping-cx.csv, t/T and C_x.
add_test(NAME validate.ib.passive-flapping-cx COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/validate/passive-flapping-cx
  ${vruns}/passive-flapping ${CMAKE_BINARY_DIR}/validation/passive-flapping-cx.csv)
set_tests_properties(validate.ib.passive-flapping-cx PROPERTIES LABELS validate DEPENDS validate.ib.passive-flapping)

# Man pages: mandoc -T lint reports nothing.
find_program(MANDOC mandoc REQUIRED)
file(GLOB man_pages CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/man/*.[157])
add_test(NAME man.lint COMMAND sh -c "out=$(${MANDOC} -T lint \"$@\" 2>&1); if [ -n \"$out\" ]; then echo \"$out\"; exit 1; fi; echo clean: $#" sh ${man_pages})
set_tests_properties(man.lint PROPERTIES LABELS golden)
# The case in fishcase(5)'s EXAMPLES validates and runs (tests/man/check-case-example).
add_test(NAME man.fishcase_example COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/man/check-case-example
  ${PROJECT_SOURCE_DIR}/man/fishcase.5 $<TARGET_FILE:fishrun>)
set_tests_properties(man.fishcase_example PROPERTIES LABELS golden)
# Every long option of a command's --help is in its man page (tests/man/check-options).
add_test(NAME man.options COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/man/check-options ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR}/man)
set_tests_properties(man.options PROPERTIES LABELS golden)
# fishkit-ib(7)'s VERIFICATION table and the README's count of misses are the recorded figures
# (tests/man/check-verification).
add_test(NAME man.verification COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/man/check-verification ${PROJECT_SOURCE_DIR}/man/fishkit-ib.7
  ${CMAKE_CURRENT_SOURCE_DIR}/validate/recorded.json ${PROJECT_SOURCE_DIR}/README.md)
set_tests_properties(man.verification PROPERTIES LABELS golden)
