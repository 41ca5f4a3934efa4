// Headless Chromium (Debian's package) driven over the DevTools protocol on a pipe
// (--remote-debugging-pipe: NUL-separated JSON on file descriptors 3 and 4), with no network
// port and no Node.js: `dyson movie` renders the viewer's own page in it, one simulated instant
// per frame, so that movies and stills come from the same renderer as the screen.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace dyson::cli::view {

class BrowserSession {
 public:
  // Starts Chromium ($DYSON_CHROMIUM, else `chromium` on PATH) with a page of width x height CSS
  // pixels at `url`. Throws ViewError when it cannot be started or does not answer.
  BrowserSession(const std::string& url, int width, int height);
  ~BrowserSession();
  BrowserSession(const BrowserSession&) = delete;
  BrowserSession& operator=(const BrowserSession&) = delete;

  // Evaluates a JavaScript expression in the page, waiting for it if it is a promise; returns
  // its value (JSON). Throws ViewError with the page's exception text.
  nlohmann::json evaluate(std::string_view expression);
  // Waits (up to 120 s) until the expression is true in the page, e.g. until a global exists.
  void wait_until(std::string_view condition);
  // The page as PNG bytes.
  std::string screenshot_png();

 private:
  nlohmann::json call(const std::string& method, nlohmann::json params, bool in_page = true);
  std::string read_message();

  pid_t pid_ = -1;
  int to_browser_ = -1;    // our end of its fd 3
  int from_browser_ = -1;  // our end of its fd 4
  std::filesystem::path profile_;
  std::string session_;  // the page's DevTools session
  std::string pending_;  // bytes read past the last message
  int next_id_ = 1;
};

}  // namespace dyson::cli::view
