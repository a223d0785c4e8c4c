configure_file(version.hpp.in ${PROJECT_BINARY_DIR}/generated/core/version.hpp @ONLY)
cordem_module(core
  SOURCES error.cpp atomic_file.cpp progress.cpp suggest.cpp
  DEPS Eigen3::Eigen fmt::fmt)
target_include_directories(cordem_core PUBLIC ${PROJECT_BINARY_DIR}/generated)
