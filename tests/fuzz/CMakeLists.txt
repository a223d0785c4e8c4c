# libFuzzer targets, one per reader (the fuzz preset: clang, -fsanitize=fuzzer-no-link,address,undefined);
# scripts/reliability.sh fuzz runs them over tests/fuzz/corpus/<target>/.
function(cordem_fuzz_target name)
  cmake_parse_arguments(F "" "" "DEPS" ${ARGN})
  add_executable(fuzz_${name} ${name}_fuzz.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${F_DEPS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  cordem_set_warnings(fuzz_${name})
endfunction()

cordem_fuzz_target(scene_toml DEPS cordem_scene)
cordem_fuzz_target(template_csv DEPS cordem_io)
cordem_fuzz_target(stl DEPS cordem_io)
cordem_fuzz_target(cordem_export DEPS cordem_analysis)
cordem_fuzz_target(liggghts DEPS cordem_analysis)
cordem_fuzz_target(edem DEPS cordem_analysis)
cordem_fuzz_target(tracking_csv DEPS cordem_analysis)
cordem_fuzz_target(conditions_csv DEPS cordem_calibrate)
cordem_fuzz_target(parameters_toml DEPS cordem_calibrate)
