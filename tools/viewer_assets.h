// The files of `cellwatch view`'s page, compiled into the binary (cmake/EmbedFiles.cmake writes
// their definitions from viewer/ at build time): the page needs no installed data and no network.
#pragma once

#include <string_view>

namespace cellwatch::tools::viewer_assets {

std::string_view page();           // viewer/viewer.html: the template
std::string_view script();         // viewer/viewer.js: the viewer
std::string_view three();          // viewer/vendor/three.module.min.js (three.js, MIT)
std::string_view three_license();  // viewer/vendor/LICENSE

}  // namespace cellwatch::tools::viewer_assets
