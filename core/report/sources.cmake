# The report embeds its HTML template and three.js (Debian's libjs-three, MIT) at build time.
set(REMESH_THREE_DIR "/usr/share/javascript/three" CACHE PATH "three.js of libjs-three")
if(NOT EXISTS "${REMESH_THREE_DIR}/three.min.js")
  message(FATAL_ERROR "three.js not found in ${REMESH_THREE_DIR} (apt-get install libjs-three; scripts/deps.sh does)")
endif()
set(_remesh_assets
  "report_template\;${CMAKE_CURRENT_LIST_DIR}/report_template.html"
  "three_js\;${REMESH_THREE_DIR}/three.min.js"
  "orbit_controls_js\;${REMESH_THREE_DIR}/examples/js/controls/OrbitControls.js")
foreach(asset ${_remesh_assets})
  list(GET asset 0 name)
  list(GET asset 1 file)
  set(out "${CMAKE_CURRENT_BINARY_DIR}/report_assets/${name}.cpp")
  add_custom_command(OUTPUT "${out}"
    COMMAND ${CMAKE_COMMAND} -DIN=${file} -DOUT=${out} -DNAME=${name}
            -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
    DEPENDS "${file}" ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
    COMMENT "Embedding ${name}")
  target_sources(remesh_core PRIVATE "${out}")
endforeach()
target_sources(remesh_core PRIVATE ${CMAKE_CURRENT_LIST_DIR}/report.cpp)
