# The coupled time loop and the run folder (explicit coupling for now).
add_library(fishkit_fsi src/run.cpp src/series.cpp src/coupling.cpp)
add_library(fishkit::fsi ALIAS fishkit_fsi)
target_include_directories(fishkit_fsi PUBLIC include)
target_link_libraries(fishkit_fsi PUBLIC fishkit::mbd fishkit::backend fishkit::case PRIVATE fishkit::geometry fishkit::kinematics)
