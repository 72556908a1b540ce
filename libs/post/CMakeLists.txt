# Post-processing: the run folder read back, swimming metrics, field operators, plots (gnuplot)
# and images (OpenCV; animated GIF with giflib).
find_package(pugixml REQUIRED)
find_package(ZLIB REQUIRED)
find_package(GIF REQUIRED)
# Debian's libopencv-{core,imgproc,imgcodecs}-dev ship no CMake or pkg-config files (those come
# with the whole libopencv-dev): find the headers and the three libraries directly.
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(m core imgproc imgcodecs)
  find_library(OPENCV_${m}_LIBRARY opencv_${m} REQUIRED)
endforeach()
add_library(fishkit_post src/series.cpp src/run_folder.cpp src/summary.cpp src/length.cpp src/plot.cpp src/convergence.cpp
  src/image_data.cpp src/field_ops.cpp src/vorticity.cpp)
add_library(fishkit::post ALIAS fishkit_post)
target_include_directories(fishkit_post PUBLIC include)
target_include_directories(fishkit_post SYSTEM PRIVATE ${OPENCV_INCLUDE_DIR})
target_link_libraries(fishkit_post PUBLIC fishkit::case nlohmann_json::nlohmann_json
  PRIVATE fishkit::mbd fishkit::geometry pugixml::pugixml ZLIB::ZLIB GIF::GIF
  ${OPENCV_core_LIBRARY} ${OPENCV_imgproc_LIBRARY} ${OPENCV_imgcodecs_LIBRARY})
