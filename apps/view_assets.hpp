// The files `deconflict view` assembles into one HTML page, embedded at build
// time by apps/view/embed.cmake: the page template, the viewer's script and
// style (apps/view/), three.js r111 with its OrbitControls (Debian's
// libjs-three) and dygraphs (libjs-dygraphs). A library's view is empty when
// its package was not installed when the build was configured.
#pragma once

#include <string_view>

namespace deconflict::cli::view_assets {

extern const std::string_view page;             // apps/view/page.html: the template with @...@ slots
extern const std::string_view viewer_js;        // apps/view/viewer.js
extern const std::string_view viewer_css;       // apps/view/viewer.css
extern const std::string_view licences;         // apps/view/LICENSES.txt
extern const std::string_view three;            // three.min.js
extern const std::string_view orbit_controls;   // examples/js/controls/OrbitControls.js
extern const std::string_view dygraphs_js;      // dygraph.min.js
extern const std::string_view dygraphs_css;     // dygraph.min.css

}  // namespace deconflict::cli::view_assets
