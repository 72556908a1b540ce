# Shapes, surface meshes, mass properties (no CGAL) and the checks, repair, file reading and
# distance queries that use CGAL (kept to the few sources that need it: CGAL headers are slow to
# compile).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
add_library(fishkit_geometry src/mesh.cpp src/mass.cpp src/shapes.cpp src/writers.cpp src/cgal_check.cpp
  src/cgal_distance.cpp src/case_shapes.cpp)
add_library(fishkit::geometry ALIAS fishkit_geometry)
target_include_directories(fishkit_geometry PUBLIC include)
target_link_libraries(fishkit_geometry PUBLIC Eigen3::Eigen fishkit::case PRIVATE CGAL::CGAL)
