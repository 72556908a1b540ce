# The multibody core (thesis Ch. 3): model, hybrid recursive dynamics, RK4 (Eigen).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
add_library(fishkit_mbd src/spatial.cpp src/model.cpp src/data.cpp src/dynamics.cpp src/integrator.cpp
  src/mass_matrix.cpp src/case_model.cpp)
add_library(fishkit::mbd ALIAS fishkit_mbd)
target_include_directories(fishkit_mbd PUBLIC include)
target_link_libraries(fishkit_mbd PUBLIC Eigen3::Eigen fishkit::case PRIVATE fishkit::geometry fishkit::kinematics)
