// `dyson view RECORDING [--port N] [--html OUT.html]` and `dyson movie RECORDING -o OUT.mp4`:
// a recording (docs/recording.md) watched in a web browser, written as one self-contained page,
// or rendered to a movie or a still (docs/viewer.md).
#pragma once

#include <iosfwd>
#include <string>

#include <CLI/CLI.hpp>

#include "cli/view/movie.hpp"

namespace dyson::cli {

struct ViewCommandOptions {
  std::string recording;
  unsigned short port = 8420;
  std::string html;  // write this self-contained file instead of serving
};

CLI::App* add_view_command(CLI::App& app, ViewCommandOptions& options);
// Serves until stopped (or writes the page); returns the exit status (1 on errors, printed on
// `err`).
int run_view_command(const ViewCommandOptions& options, std::ostream& out, std::ostream& err);

CLI::App* add_movie_command(CLI::App& app, cli::view::MovieOptions& options);
int run_movie_command(const cli::view::MovieOptions& options, std::ostream& out, std::ostream& err);

}  // namespace dyson::cli
