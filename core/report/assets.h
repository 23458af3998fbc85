#pragma once
/// @file assets.h
/// Internal to core/report: texts compiled into the library (cmake/embed_text.cmake), so that
/// the binaries write self-contained reports without any file beside them.
/// three.js and its OrbitControls (MIT) come from Debian's libjs-three at build time.

#include <string_view>

namespace remesh::report::assets {

std::string_view report_template();   ///< core/report/report_template.html
std::string_view three_js();          ///< three.min.js
std::string_view orbit_controls_js(); ///< examples/js/controls/OrbitControls.js

}  // namespace remesh::report::assets
