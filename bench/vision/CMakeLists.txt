find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(cordem_bench_vision track_bench.cpp)
target_link_libraries(cordem_bench_vision PRIVATE cordem_vision cordem_geometry opencv_core opencv_imgproc
  opencv_imgcodecs benchmark::benchmark benchmark::benchmark_main)
target_include_directories(cordem_bench_vision PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_include_directories(cordem_bench_vision SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
cordem_set_warnings(cordem_bench_vision)
