# Depth-error stage (thesis §4.4): feature pixels, exact Euclidean distance transform with
# nearest-feature labels, perceived-depth error and its MSE, depth-adaptive ridge threshold,
# harmonic fill-in, and the stereo-matcher model (OpenCV StereoSGBM, issue 23).
# CPU only; reads G-buffer data as plain arrays (no GL).
#
# OpenCV: Debian's libopencv-calib3d-dev ships the headers and libraries but no CMake config
# (that is in libopencv-dev), so the two libraries are found directly.
find_path(STEREOTOON_OPENCV_INCLUDE opencv2/calib3d.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(STEREOTOON_OPENCV_CALIB3D opencv_calib3d REQUIRED)
find_library(STEREOTOON_OPENCV_CORE opencv_core REQUIRED)
add_library(st_depth STATIC distance_transform.cpp depth_error.cpp adaptive_threshold.cpp
  harmonic_depth.cpp stereo_matcher.cpp)
target_link_libraries(st_depth PUBLIC st_image st_mesh st_view
  PRIVATE ${STEREOTOON_OPENCV_CALIB3D} ${STEREOTOON_OPENCV_CORE})
target_include_directories(st_depth SYSTEM PRIVATE ${STEREOTOON_OPENCV_INCLUDE})
