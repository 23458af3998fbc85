remesh_add_test(report_test ${CMAKE_CURRENT_LIST_DIR}/report_test.cpp)

# The report of a real job (fandisk: creases drawn; an analytic sphere: accuracy plots and
# error colours) rendered in headless Chromium (Debian's chromium, which scripts/deps.sh
# --test installs): no JavaScript error, a non-blank WebGL canvas, the plots present; the
# screenshots are kept as build/tests/report/*.png.
foreach(case fandisk sphere)
  add_test(NAME report_render_${case}
    COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/render_test.sh $<TARGET_FILE:remesh-client>
            ${PROJECT_SOURCE_DIR}/tests/data ${CMAKE_CURRENT_BINARY_DIR}/report ${case})
  set_tests_properties(report_render_${case} PROPERTIES TIMEOUT 300 LABELS "report;cli"
                       SKIP_RETURN_CODE 77)
endforeach()
