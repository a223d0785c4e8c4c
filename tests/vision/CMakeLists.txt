# The image tracker on sequences the tests render themselves (tests/support/grain_render.hpp).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
cordem_test_binary(cordem_vision_tests
  SOURCES grain_tracker_test.cpp
  DEPS cordem_vision cordem_analysis cordem_geometry opencv_core opencv_imgproc opencv_imgcodecs
  LABELS unit physics)
target_include_directories(cordem_vision_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
