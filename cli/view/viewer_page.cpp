#include "cli/view/viewer_page.hpp"

#include <unistd.h>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "compiler/driver/toolchain_layout.hpp"
#include "cli/view/view_error.hpp"
#include "runtime/recording/base64.hpp"

namespace dyson::cli::view {
namespace {

namespace fs = std::filesystem;

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ViewError("cannot read the viewer's '" + path.string() +
                    "' (build the viewer, or set DYSON_VIEWER_DIR to a folder with index.html, "
                    "viewer.js and viewer.css)");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Replaces the region from "<!-- NAME:BEGIN -->" to "<!-- NAME:END -->" (both included).
void replace_marked(std::string& html, const std::string& name, const std::string& with) {
  const std::string begin = "<!-- " + name + ":BEGIN -->", end = "<!-- " + name + ":END -->";
  const std::size_t from = html.find(begin);
  const std::size_t to = from == std::string::npos ? from : html.find(end, from);
  if (to == std::string::npos) {
    throw ViewError("the viewer's index.html has no " + name + " markers: rebuild the viewer");
  }
  html.replace(from, to + end.size() - from, with);
}

// "</script" (any case) inside inlined text would end the element: break it as "<\/script".
std::string escape_closing(std::string text, std::string_view tag) {
  for (std::size_t at = 0; (at = text.find("</", at)) != std::string::npos; at += 3) {
    const std::string_view rest = std::string_view(text).substr(at + 2, tag.size());
    bool same = rest.size() == tag.size();
    for (std::size_t k = 0; same && k < tag.size(); ++k) {
      same = (rest[k] | 0x20) == tag[k];
    }
    if (same) text.insert(at + 1, "\\");
  }
  return text;
}

}  // namespace

fs::path viewer_directory() {
  if (const char* dir = std::getenv("DYSON_VIEWER_DIR"); dir != nullptr && *dir != '\0') return dir;
  return compiler::toolchain_layout().viewer_directory;
}

ViewerPage load_viewer_page() {
  const fs::path dir = viewer_directory();
  return {read_file(dir / "index.html"), read_file(dir / "viewer.js"),
          read_file(dir / "viewer.css")};
}

std::string self_contained_html(const ViewerPage& page, std::string_view recording) {
  std::string html = page.index_html;
  replace_marked(html, "DYSON-VIEWER-CSS",
                 "<style>" + escape_closing(page.viewer_css, "style") + "</style>");
  replace_marked(html, "DYSON-RECORDING",
                 "<script id=\"dyson-recording\" type=\"application/octet-stream\">" +
                     runtime::recording::base64_encode(recording) + "</script>");
  replace_marked(html, "DYSON-VIEWER-JS",
                 "<script>" + escape_closing(page.viewer_js, "script") + "</script>");
  return html;
}

}  // namespace dyson::cli::view
