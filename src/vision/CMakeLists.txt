# Image sequences to tracks (docs/laboratory.md). The one target that links OpenCV, privately: its
# header has no OpenCV type, so nothing else compiles against OpenCV.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
cordem_module(vision
  SOURCES grain_tracker.cpp
  DEPS cordem_core cordem_io nlohmann_json::nlohmann_json fmt::fmt)
target_include_directories(cordem_vision SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(cordem_vision PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)
