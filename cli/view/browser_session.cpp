#include "cli/view/browser_session.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "cli/view/view_error.hpp"
#include "runtime/recording/base64.hpp"

extern char** environ;

namespace dyson::cli::view {
namespace {

// How long one DevTools call may take: loading a large recording, or a slow software render.
constexpr int kAnswerTimeoutMs = 120'000;

std::string chromium_program() {
  const char* given = std::getenv("DYSON_CHROMIUM");
  return given != nullptr && *given != '\0' ? given : "chromium";
}

void write_all(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t written = ::write(fd, bytes.data(), bytes.size());
    if (written < 0) {
      if (errno == EINTR) continue;
      throw ViewError(std::string("cannot talk to Chromium: ") + std::strerror(errno));
    }
    bytes.remove_prefix(static_cast<std::size_t>(written));
  }
}

}  // namespace

BrowserSession::BrowserSession(const std::string& url, int width, int height) {
  char profile[] = "/tmp/dyson-chromium-XXXXXX";
  if (::mkdtemp(profile) == nullptr) {
    throw ViewError(std::string("cannot create a browser profile folder: ") + std::strerror(errno));
  }
  profile_ = profile;
  int commands[2], answers[2];
  if (::pipe(commands) != 0 || ::pipe(answers) != 0) {
    throw ViewError(std::string("cannot create pipes: ") + std::strerror(errno));
  }
  // The machine has no GPU and no network: software WebGL (SwiftShader), and none of Chromium's
  // background connections.
  const std::vector<std::string> argv = {
      chromium_program(),
      "--headless",
      "--no-sandbox",
      "--use-angle=swiftshader",
      "--enable-unsafe-swiftshader",
      "--no-first-run",
      "--no-default-browser-check",
      "--disable-background-networking",
      "--disable-component-update",
      "--disable-sync",
      "--disable-quic",
      "--disable-extensions",
      "--hide-scrollbars",
      "--mute-audio",
      "--allow-file-access-from-files",
      "--user-data-dir=" + profile_.string(),
      "--window-size=" + std::to_string(width) + "," + std::to_string(height),
      "--remote-debugging-pipe",
      "about:blank"};
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, commands[0], 3);
  posix_spawn_file_actions_adddup2(&actions, answers[1], 4);
  // Chromium's own chatter (GPU and D-Bus warnings on a headless machine) is not the user's.
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  const int rc = posix_spawnp(&pid_, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(commands[0]);
  ::close(answers[1]);
  to_browser_ = commands[1];
  from_browser_ = answers[0];
  if (rc != 0) {
    pid_ = -1;
    throw ViewError("cannot run '" + argv[0] + "': " + std::strerror(rc) +
                    " (install Debian's chromium, or set DYSON_CHROMIUM)");
  }
  ::fcntl(to_browser_, F_SETFD, FD_CLOEXEC);
  ::fcntl(from_browser_, F_SETFD, FD_CLOEXEC);

  const nlohmann::json target = call("Target.createTarget", {{"url", "about:blank"}}, false);
  const nlohmann::json attached =
      call("Target.attachToTarget", {{"targetId", target.value("targetId", "")}, {"flatten", true}},
           false);
  session_ = attached.value("sessionId", "");
  if (session_.empty()) throw ViewError("Chromium opened no page to render in");
  call("Emulation.setDeviceMetricsOverride",
       {{"width", width}, {"height", height}, {"deviceScaleFactor", 1}, {"mobile", false}});
  call("Page.enable", nlohmann::json::object());
  call("Page.navigate", {{"url", url}});
}

BrowserSession::~BrowserSession() {
  if (to_browser_ >= 0) ::close(to_browser_);
  if (from_browser_ >= 0) ::close(from_browser_);
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
  std::error_code error;
  if (!profile_.empty()) std::filesystem::remove_all(profile_, error);
}

nlohmann::json BrowserSession::evaluate(std::string_view expression) try {
  const nlohmann::json result =
      call("Runtime.evaluate",
           {{"expression", expression}, {"awaitPromise", true}, {"returnByValue", true}});
  if (result.contains("exceptionDetails")) {
    const nlohmann::json& details = result.at("exceptionDetails");
    std::string text = details.value("text", "an exception");
    if (details.contains("exception")) {
      text = details.at("exception").value("description", text);
    }
    throw ViewError("the viewer page failed: " + text);
  }
  return result.at("result").value("value", nlohmann::json());
} catch (const nlohmann::json::exception& e) {
  throw ViewError(std::string("Chromium's answer to an evaluation is not as expected: ") +
                  e.what());
}

void BrowserSession::wait_until(std::string_view condition) {
  const std::string check = "!!(" + std::string(condition) + ")";
  for (int attempt = 0; attempt < 1200; ++attempt) {
    // Until the navigation commits, the old page may answer, or none.
    try {
      const nlohmann::json ready = evaluate(check);
      if (ready.is_boolean() && ready.get<bool>()) return;
    } catch (const ViewError&) {
    }
    ::usleep(100'000);
  }
  throw ViewError("the viewer page did not load within 120 s");
}

std::string BrowserSession::screenshot_png() {
  const nlohmann::json shot = call("Page.captureScreenshot", {{"format", "png"}});
  const auto data = shot.find("data");
  if (data == shot.end() || !data->is_string()) throw ViewError("Chromium sent no screenshot");
  std::optional<std::string> png = runtime::recording::base64_decode(data->get<std::string>());
  if (!png) throw ViewError("Chromium returned a screenshot that is not base64");
  return std::move(*png);
}

nlohmann::json BrowserSession::call(const std::string& method, nlohmann::json params,
                                    bool in_page) {
  const int id = next_id_++;
  nlohmann::json message = {{"id", id}, {"method", method}, {"params", std::move(params)}};
  if (in_page) message["sessionId"] = session_;
  write_all(to_browser_, message.dump() + '\0');
  while (true) {
    const nlohmann::json answer = nlohmann::json::parse(read_message(), nullptr, false);
    if (!answer.is_object() || !answer.contains("id") || answer.at("id") != id) continue;
    if (answer.contains("error")) {
      const nlohmann::json& error = answer.at("error");
      throw ViewError("Chromium refused " + method + ": " +
                      (error.is_object() ? error.value("message", std::string("no reason given"))
                                         : error.dump()));
    }
    const nlohmann::json result = answer.value("result", nlohmann::json::object());
    if (!result.is_object()) throw ViewError("Chromium answered " + method + " with no result");
    return result;
  }
}

std::string BrowserSession::read_message() {
  while (true) {
    const std::size_t end = pending_.find('\0');
    if (end != std::string::npos) {
      std::string message = pending_.substr(0, end);
      pending_.erase(0, end + 1);
      return message;
    }
    pollfd ready{from_browser_, POLLIN, 0};
    const int polled = ::poll(&ready, 1, kAnswerTimeoutMs);
    if (polled < 0 && errno == EINTR) continue;
    if (polled == 0) throw ViewError("Chromium did not answer within 120 s");
    char buffer[1 << 16];
    const ssize_t got = ::read(from_browser_, buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) throw ViewError("Chromium stopped (it could not start, or it crashed)");
    pending_.append(buffer, static_cast<std::size_t>(got));
  }
}

}  // namespace dyson::cli::view
