# `cordem view`: one self-contained HTML page that plays a run in 3D. three.js (third_party/three, from npm) and the
# page's own template are compiled in at build time, so neither building nor viewing needs a network.
set(view_embedded
  page_template=${CMAKE_CURRENT_SOURCE_DIR}/page.html
  three_core=${PROJECT_SOURCE_DIR}/third_party/three/three.core.min.js
  three_module=${PROJECT_SOURCE_DIR}/third_party/three/three.module.min.js)
set(view_embedded_depends)
foreach(entry ${view_embedded})
  string(REPLACE "=" ";" pair "${entry}")
  list(GET pair 1 path)
  list(APPEND view_embedded_depends ${path})
endforeach()
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded.cpp
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/embedded.cpp -DNAMESPACE=cordem::view::embedded
          "-DFILES=${view_embedded}" -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${view_embedded_depends} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding three.js and the view page template"
  VERBATIM)

cordem_module(view
  SOURCES page.cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded.cpp
  DEPS cordem_core cordem_io nlohmann_json::nlohmann_json fmt::fmt)
