#include "cli/view_command.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>

#include "cli/view/http_server.hpp"
#include "cli/view/view_error.hpp"
#include "cli/view/viewer_page.hpp"
#include "runtime/recording/reader.hpp"

namespace dyson::cli {
namespace {

namespace fs = std::filesystem;
using cli::view::ViewError;
using runtime::recording::Recording;
using runtime::recording::RecordingError;

// What the user is about to look at, in one line (and a warning for a cut-short file).
void describe(const Recording& r, const std::string& path, std::ostream& out) {
  const double seconds = r.iterations().empty() ? 0.0 : r.iterations().back().duration;
  fmt::print(out, "{}: {}, {} frames", path, r.system(), r.num_frames());
  if (r.training()) {
    fmt::print(out, ", {} iterations", r.iterations().size());
  } else {
    fmt::print(out, ", {:.3g} s", seconds);
  }
  out << '\n';
  if (r.truncated_bytes() > 0) {
    fmt::print(out,
               "warning: the recording ends with {} bytes of an incomplete record (the run was "
               "stopped or is still running); it opens up to its last complete frame\n",
               r.truncated_bytes());
  }
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return std::move(bytes).str();
}

std::pair<int, int> parse_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0;
  std::istringstream in(text);
  if (!(in >> w >> x >> h) || x != 'x' || !in.eof()) {
    throw CLI::ValidationError("--size", "'" + text + "': write WIDTHxHEIGHT, e.g. 1280x720");
  }
  return {w, h};
}

// Runs `body`; a bad recording, or a browser, encoder or file that fails, is reported on `err`
// with exit status 1.
template <class Body>
int reporting_errors(std::ostream& err, Body&& body) {
  try {
    return body();
  } catch (const RecordingError& e) {
    err << e.what() << '\n';
  } catch (const ViewError& e) {
    err << "error: " << e.what() << '\n';
  }
  return 1;
}

}  // namespace

CLI::App* add_view_command(CLI::App& app, ViewCommandOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "view", "watch a recording in a web browser (served on 127.0.0.1), or write it as one page");
  cmd->add_option("recording", o.recording, "the recording (dyson run --record FILE)")->required();
  cmd->add_option("--port", o.port, "the port on 127.0.0.1 (0: any free one)")
      ->capture_default_str();
  cmd->add_option("--html", o.html,
                  "write one self-contained HTML file (opens from disk, can be mailed) and exit")
      ->type_name("OUT.html");
  return cmd;
}

int run_view_command(const ViewCommandOptions& o, std::ostream& out, std::ostream& err) {
  return reporting_errors(err, [&] {
    const Recording recording = Recording::read(o.recording);
    describe(recording, o.recording, out);
    const cli::view::ViewerPage page = cli::view::load_viewer_page();
    if (!o.html.empty()) {
      const std::string partial = o.html + ".partial";
      std::ofstream file(partial, std::ios::binary | std::ios::trunc);
      file << cli::view::self_contained_html(page, read_bytes(o.recording));
      file.close();
      if (!file || std::rename(partial.c_str(), o.html.c_str()) != 0) {
        fs::remove(partial);
        throw ViewError("cannot write '" + o.html + "'");
      }
      fmt::print(out, "page: {}\n", fs::absolute(o.html).string());
      return 0;
    }
    cli::view::serve_viewer(page, o.recording, o.port, [&](unsigned short port) {
      fmt::print(out, "viewer: http://127.0.0.1:{}/  (Ctrl-C stops it)\n", port);
      out.flush();
    });
    return 0;
  });
}

CLI::App* add_movie_command(CLI::App& app, cli::view::MovieOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "movie", "render a recording to an MP4 movie (or a PNG still) in headless Chromium");
  cmd->add_option("recording", o.recording, "the recording (dyson run --record FILE)")->required();
  cmd->add_option("-o,--output", o.output, "the movie (.mp4), or the still with --png")
      ->required()
      ->type_name("OUT");
  cmd->add_option("--from", o.from, "start, simulated seconds into the iteration (default 0)")
      ->type_name("SECONDS");
  cmd->add_option("--to", o.to, "end, simulated seconds (default: the iteration's end)")
      ->type_name("SECONDS");
  cmd->add_option("--fps", o.fps, "frames per second of movie")->capture_default_str();
  cmd->add_option("--speed", o.speed, "simulated seconds per second of movie (0.25: slow motion)")
      ->capture_default_str();
  cmd->add_option_function<std::string>(
         "--size",
         [&o](const std::string& text) { std::tie(o.width, o.height) = parse_size(text); },
         "frame size in pixels (default 1280x720)")
      ->type_name("WxH");
  cmd->add_option("--camera", o.camera,
                  "follow (the robot), fixed, top, or course (the whole iteration from above)")
      ->capture_default_str();
  cmd->add_option("--quality", o.quality, "high, or fast (no antialiasing, simpler shading)")
      ->capture_default_str();
  cmd->add_option("--iteration", o.iteration, "the training iteration to show (default: the last)")
      ->type_name("K");
  cmd->add_option("--outtakes", o.outtakes,
                  "out-takes: the last seconds of each of these iterations, captioned, in a row")
      ->delimiter(',')
      ->type_name("K1,K2,...");
  cmd->add_option("--outtake-seconds", o.outtake_seconds, "how much of each out-take")
      ->capture_default_str();
  cmd->add_option("--png", o.png_time, "write a still at this time instead of a movie")
      ->type_name("T");
  return cmd;
}

int run_movie_command(const cli::view::MovieOptions& o, std::ostream& out, std::ostream& err) {
  return reporting_errors(err, [&] {
    cli::view::make_movie(o, out);
    return 0;
  });
}

}  // namespace dyson::cli
