// The self-contained page: the recording, the script and the style inlined at their markers, with
// nothing in them able to close their element early.
#include "cli/view/viewer_page.hpp"

#include <gtest/gtest.h>

#include "cli/view/view_error.hpp"
#include "runtime/recording/base64.hpp"

namespace dyson::cli::view {
namespace {

const ViewerPage kPage{
    "<html><head><!-- DYSON-VIEWER-CSS:BEGIN --><link href=viewer.css><!-- "
    "DYSON-VIEWER-CSS:END --></head><body><!-- DYSON-RECORDING:BEGIN --><!-- "
    "DYSON-RECORDING:END --><!-- DYSON-VIEWER-JS:BEGIN --><script src=viewer.js></script><!-- "
    "DYSON-VIEWER-JS:END --></body></html>",
    "const s = '</script><script>alert(1)</script>'; const t = '</SCRIPT >';", "a{} </style>"};

TEST(ViewerPage, InlinesEverythingAtTheMarkers) {
  const std::string html = self_contained_html(kPage, std::string("\x00\x01rec", 5));
  EXPECT_EQ(html.find("viewer.css"), std::string::npos);
  EXPECT_EQ(html.find("viewer.js"), std::string::npos);
  EXPECT_NE(
      html.find("<script id=\"dyson-recording\" type=\"application/octet-stream\">" +
                runtime::recording::base64_encode(std::string("\x00\x01rec", 5)) + "</script>"),
      std::string::npos);
  // Exactly the elements the page itself opens and closes: none from inside the script.
  std::size_t closings = 0;
  for (std::size_t at = 0; (at = html.find("</script>", at)) != std::string::npos; ++at) {
    ++closings;
  }
  EXPECT_EQ(closings, 2u);  // the recording's and the viewer's
  EXPECT_NE(html.find("<\\/script><script>alert(1)<\\/script>"), std::string::npos);
  EXPECT_NE(html.find("<\\/SCRIPT >"), std::string::npos);
  EXPECT_NE(html.find("<style>a{} <\\/style></style>"), std::string::npos);
}

TEST(ViewerPage, MissingMarkersAreAClearError) {
  ViewerPage page = kPage;
  page.index_html = "<html></html>";
  try {
    self_contained_html(page, "");
    ADD_FAILURE() << "no error";
  } catch (const ViewError& e) {
    EXPECT_NE(std::string(e.what()).find("no DYSON-VIEWER-CSS markers"), std::string::npos);
  }
}

}  // namespace
}  // namespace dyson::cli::view
