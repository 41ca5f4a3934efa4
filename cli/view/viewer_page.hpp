// The viewer's page as the build bundled it (viewer/, docs/viewer.md): index.html, viewer.js and
// viewer.css, found at run time, and the one self-contained HTML file made from them and a
// recording (for `dyson view --html` and for the movies' headless browser).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace dyson::cli::view {

struct ViewerPage {
  std::string index_html;
  std::string viewer_js;
  std::string viewer_css;
};

// $DYSON_VIEWER_DIR if set, else the build tree's bundle, else <prefix>/share/dyson/viewer
// beside the installed `dyson` (<prefix>/bin/dyson).
std::filesystem::path viewer_directory();
// Throws ViewError naming the folder when a file is missing.
ViewerPage load_viewer_page();

// index.html with the stylesheet, the script and the recording (base64) inlined at the page's
// DYSON-*:BEGIN/END markers; the script and style are escaped so that nothing in them can close
// their element early.
std::string self_contained_html(const ViewerPage& page, std::string_view recording);

}  // namespace dyson::cli::view
