# The coupled time loop, the run folder and its checkpoints.
add_library(fishkit_fsi src/run.cpp src/series.cpp src/coupling.cpp src/checkpoint.cpp src/files.cpp src/motion.cpp src/model.cpp
            src/tree_added_mass.cpp src/jitter.cpp)
add_library(fishkit::fsi ALIAS fishkit_fsi)
target_include_directories(fishkit_fsi PUBLIC include)
target_link_libraries(fishkit_fsi PUBLIC fishkit::mbd fishkit::backend fishkit::case PRIVATE fishkit::geometry fishkit::kinematics PkgConfig::XXHASH)
