# The calibration module: numerics, forward-model registry, journaled campaign runner.
# The paper's data (data/paper/) is compiled in, so the default campaign needs no data path.
set(builtin_conditions ${PROJECT_SOURCE_DIR}/data/paper/table1_kinematic_cor.csv)
set(builtin_parameters ${PROJECT_SOURCE_DIR}/data/paper/parameters.toml)
set(builtin_measurements ${PROJECT_SOURCE_DIR}/data/paper/experiment_post_collision.csv)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${builtin_conditions} ${builtin_parameters} ${builtin_measurements})
foreach(kind CONDITIONS PARAMETERS MEASUREMENTS)
  string(TOLOWER ${kind} lower)
  file(READ ${builtin_${lower}} hex HEX)
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," CORDEM_BUILTIN_${kind} "${hex}")
endforeach()
configure_file(builtin_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_data.cpp @ONLY)

cordem_module(calibrate
  SOURCES
    bootstrap.cpp
    campaign.cpp
    forward_model.cpp
    golden_section.cpp
    inputs.cpp
    journal.cpp
    measured_fit.cpp
    mpi_farm.cpp
    outputs.cpp
    quadratic_fit.cpp
    root_finder.cpp
    scheduler.cpp
    sha256.cpp
    synthetic_model.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/builtin_data.cpp
  DEPS cordem_core cordem_io tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json fmt::fmt Eigen3::Eigen
       Threads::Threads)
if(CORDEM_HAVE_MPI)
  target_link_libraries(cordem_calibrate PRIVATE MPI::MPI_CXX)
  target_compile_definitions(cordem_calibrate PRIVATE CORDEM_HAVE_MPI=1 OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
endif()
