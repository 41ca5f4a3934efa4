// `dyson movie RECORDING -o OUT.mp4`: the viewer's page rendered in headless Chromium one frame
// per instant of simulated time (so a movie is the same whatever the machine's speed), encoded
// by ffmpeg (H.264, yuv420p: plays everywhere); or one still (`--png T`).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "runtime/recording/reader.hpp"

namespace dyson::cli::view {

struct MovieOptions {
  std::string recording;
  std::string output;                  // .mp4 (or the still's .png with `png_time`)
  std::optional<double> from, to;      // simulated seconds within the iteration
  double fps = 30.0;                   // frames per second of movie
  double speed = 1.0;                  // simulated seconds per second of movie
  int width = 1280, height = 720;      // pixels
  std::string camera = "follow";       // follow, fixed, top or course
  std::string quality = "high";        // high (antialiased, lit) or fast (viewer/README.md)
  std::int64_t iteration = 0;          // 0: the last one
  std::vector<std::int64_t> outtakes;  // the last `outtake_seconds` of each, captioned
  double outtake_seconds = 3.0;
  std::optional<double> png_time;  // a still at this time instead of a movie
};

// One stretch of a movie: an iteration from one instant to another, with its caption.
struct MovieSegment {
  std::int64_t iteration = 1;
  double from = 0.0, to = 0.0;
  std::string caption;
};

// The segments `options` ask for, checked against the recording (an iteration it does not have,
// from > to, a time outside the iteration): throws ViewError.
std::vector<MovieSegment> movie_segments(const MovieOptions& options,
                                         const runtime::recording::Recording& recording);
// The simulated instants of a segment's frames: from, from + speed / fps, ... up to `to`.
std::vector<double> frame_times(const MovieSegment& segment, double fps, double speed);

// Renders and encodes; prints what was written on `out`. Throws ViewError (and RecordingError).
void make_movie(const MovieOptions& options, std::ostream& out);

}  // namespace dyson::cli::view
