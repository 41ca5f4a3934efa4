#include "cli/view/movie.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>

#include "cli/view/browser_session.hpp"
#include "cli/view/view_error.hpp"
#include "cli/view/viewer_page.hpp"

extern char** environ;

namespace dyson::cli::view {
namespace {

namespace fs = std::filesystem;
using runtime::recording::IterationSummary;
using runtime::recording::Recording;

const IterationSummary& find_iteration(const Recording& recording, std::int64_t iteration) {
  if (recording.iterations().empty()) throw ViewError("the recording has no frames");
  if (iteration == 0) return recording.iterations().back();
  for (const IterationSummary& it : recording.iterations()) {
    if (it.iteration == iteration) return it;
  }
  throw ViewError(fmt::format("the recording has no iteration {} (it has {} to {})", iteration,
                              recording.iterations().front().iteration,
                              recording.iterations().back().iteration));
}

// A temporary folder removed on every way out.
class TemporaryFolder {
 public:
  TemporaryFolder() {
    char name[] = "/tmp/dyson-movie-XXXXXX";
    if (::mkdtemp(name) == nullptr) {
      throw ViewError(std::string("cannot create a temporary folder: ") + std::strerror(errno));
    }
    path_ = name;
  }
  ~TemporaryFolder() {
    std::error_code error;
    fs::remove_all(path_, error);
  }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// ffmpeg reading PNG frames on its standard input.
class Encoder {
 public:
  Encoder(const std::string& output, double fps) {
    int fds[2];
    if (::pipe(fds) != 0)
      throw ViewError(std::string("cannot create a pipe: ") + std::strerror(errno));
    const std::vector<std::string> argv = {
        "ffmpeg", "-hide_banner", "-loglevel", "error", "-y", "-f", "image2pipe", "-framerate",
        fmt::format("{}", fps), "-c:v", "png", "-i", "-",
        // yuv420p needs even sizes; libx264 at CRF 18 is visually lossless for diagrams.
        "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf",
        "18", "-movflags", "+faststart", output};
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[0], 0);
    posix_spawn_file_actions_addclose(&actions, fds[1]);
    const int rc = posix_spawnp(&pid_, "ffmpeg", &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[0]);
    input_ = fds[1];
    if (rc != 0) {
      ::close(input_);
      throw ViewError(std::string("cannot run ffmpeg: ") + std::strerror(rc) +
                      " (install Debian's ffmpeg)");
    }
  }
  ~Encoder() {
    if (input_ >= 0) ::close(input_);
    if (pid_ > 0) wait();
  }
  Encoder(const Encoder&) = delete;
  Encoder& operator=(const Encoder&) = delete;

  void add_frame(std::string_view png) {
    while (!png.empty()) {
      const ssize_t written = ::write(input_, png.data(), png.size());
      if (written < 0 && errno == EINTR) continue;
      if (written < 0) throw ViewError("ffmpeg stopped taking frames (see its message above)");
      png.remove_prefix(static_cast<std::size_t>(written));
    }
  }
  void finish() {
    ::close(input_);
    input_ = -1;
    if (wait() != 0) throw ViewError("ffmpeg failed to encode the movie (see its message above)");
  }

 private:
  int wait() {
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  }
  pid_t pid_ = -1;
  int input_ = -1;
};

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return std::move(bytes).str();
}

void check(const MovieOptions& o) {
  if (!(o.fps > 0.0) || !std::isfinite(o.fps) || o.fps > 240.0) {
    throw ViewError(fmt::format("--fps {}: between 0 and 240 frames per second", o.fps));
  }
  if (!(o.speed > 0.0) || !std::isfinite(o.speed)) {
    throw ViewError(fmt::format("--speed {}: a positive factor", o.speed));
  }
  if (o.width < 16 || o.height < 16 || o.width > 7680 || o.height > 4320) {
    throw ViewError(fmt::format("--size {}x{}: from 16x16 to 7680x4320", o.width, o.height));
  }
  if (o.camera != "follow" && o.camera != "fixed" && o.camera != "top" && o.camera != "course") {
    throw ViewError("--camera " + o.camera + ": follow, fixed, top or course");
  }
  if (o.quality != "high" && o.quality != "fast") {
    throw ViewError("--quality " + o.quality + ": high or fast");
  }
  if (!(o.outtake_seconds > 0.0) || !std::isfinite(o.outtake_seconds)) {
    throw ViewError("--outtake-seconds: a positive number of seconds");
  }
}

}  // namespace

std::vector<MovieSegment> movie_segments(const MovieOptions& o, const Recording& recording) {
  std::vector<MovieSegment> segments;
  if (!o.outtakes.empty()) {
    for (const std::int64_t k : o.outtakes) {
      const IterationSummary& it = find_iteration(recording, k);
      segments.push_back({it.iteration, std::max(0.0, it.duration - o.outtake_seconds), it.duration,
                          fmt::format("iteration {}", it.iteration)});
    }
    return segments;
  }
  const IterationSummary& it = find_iteration(recording, o.iteration);
  MovieSegment segment{it.iteration, o.from.value_or(0.0), o.to.value_or(it.duration),
                       recording.training() ? fmt::format("iteration {}", it.iteration) : ""};
  const auto inside = [&](double t) { return t >= 0.0 && t <= it.duration + 1e-9; };
  if (!inside(segment.from) || !inside(segment.to) || segment.from > segment.to) {
    throw ViewError(fmt::format("--from {} --to {}: iteration {} lasts from 0 to {} s",
                                segment.from, segment.to, it.iteration, it.duration));
  }
  segments.push_back(segment);
  return segments;
}

std::vector<double> frame_times(const MovieSegment& segment, double fps, double speed) {
  std::vector<double> times;
  const double step = speed / fps;
  // Computed as from + n step, never accumulated; the end is included up to rounding.
  for (std::int64_t n = 0;; ++n) {
    const double t = segment.from + static_cast<double>(n) * step;
    if (t > segment.to + 1e-9 * std::max(1.0, segment.to)) break;
    times.push_back(std::min(t, segment.to));
  }
  return times;
}

void make_movie(const MovieOptions& o, std::ostream& out) {
  check(o);
  const Recording recording = Recording::read(o.recording);
  MovieOptions still = o;
  if (o.png_time) still.from = still.to = *o.png_time;
  const std::vector<MovieSegment> segments = movie_segments(still, recording);

  TemporaryFolder folder;
  const fs::path page = folder.path() / "movie.html";
  std::ofstream(page, std::ios::binary)
      << self_contained_html(load_viewer_page(), read_bytes(o.recording));
  BrowserSession browser(
      fmt::format("file://{}?movie=1&camera={}&quality={}", page.string(), o.camera, o.quality),
      o.width, o.height);
  browser.wait_until("window.dysonViewer && document.readyState === 'complete'");
  browser.evaluate("window.dysonViewer.ready.then(() => true)");

  // A segment starts with its iteration selected (the camera frames it) and its caption; then
  // each frame is one seek to a simulated instant and one screenshot.
  const auto begin = [&](const MovieSegment& segment) {
    browser.evaluate(
        fmt::format("window.dysonViewer.setIteration({}), window.dysonViewer.setCaption({}), true",
                    segment.iteration, nlohmann::json(segment.caption).dump()));
  };
  const auto show = [&](double t) {
    browser.evaluate(fmt::format("window.dysonViewer.seek({}), true", t));
    return browser.screenshot_png();
  };
  if (o.png_time) {
    begin(segments.front());
    const std::string png = show(*o.png_time);
    std::ofstream file(o.output, std::ios::binary);
    file << png;
    if (!file.flush()) throw ViewError("cannot write '" + o.output + "'");
    fmt::print(out, "still: {} ({}x{}, t = {} s of iteration {})\n",
               fs::absolute(o.output).string(), o.width, o.height, *o.png_time,
               segments.front().iteration);
    return;
  }
  ::signal(SIGPIPE, SIG_IGN);  // a failing ffmpeg is reported by write(), not by a signal
  Encoder encoder(o.output, o.fps);
  std::size_t frames = 0;
  for (const MovieSegment& segment : segments) {
    begin(segment);
    for (const double t : frame_times(segment, o.fps, o.speed)) {
      encoder.add_frame(show(t));
      ++frames;
    }
  }
  encoder.finish();
  fmt::print(out, "movie: {} ({} frames at {} fps, {}x{}, {:.2f} s)\n",
             fs::absolute(o.output).string(), frames, o.fps, o.width, o.height,
             static_cast<double>(frames) / o.fps);
}

}  // namespace dyson::cli::view
