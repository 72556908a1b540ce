# Motion laws: fin-ray deformation (eqs. 4.9-4.10, 5.1-5.3), midline -> hinge angles (4.5-4.6).
add_library(fishkit_kinematics src/fin_ray.cpp src/midline.cpp)
add_library(fishkit::kinematics ALIAS fishkit_kinematics)
target_include_directories(fishkit_kinematics PUBLIC include)
