# The HTML player in headless Chromium and the VTK frames in ParaView's Python (docs/view.md, docs/formats.md).
# Each is skipped (exit 77) only where its program is absent; scripts/install-deps.sh installs Chromium and .ci/run
# installs ParaView.
find_program(CORDEM_CHROMIUM NAMES chromium chromium-browser)
find_program(CORDEM_PVPYTHON pvpython)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

add_test(NAME view_chromium
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/chromium_check.py $<TARGET_FILE:cordem>
          "${CORDEM_CHROMIUM}" ${CMAKE_CURRENT_BINARY_DIR}/chromium)
add_test(NAME view_paraview
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/paraview_test.sh $<TARGET_FILE:cordem> "${CORDEM_PVPYTHON}"
          ${CMAKE_CURRENT_BINARY_DIR}/paraview)
set_tests_properties(view_chromium view_paraview PROPERTIES LABELS cli SKIP_RETURN_CODE 77 TIMEOUT 300)
