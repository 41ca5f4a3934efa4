// Reads a recording (docs/recording.md) back: for `dyson view` and `dyson movie`, which check a
// file before serving or rendering it, and for tests. It trusts nothing in the file: sizes are
// checked against each other, a truncated tail is reported, and a newer version is refused.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "runtime/recording/format.hpp"

namespace dyson::runtime::recording {

// "<path>: error: <what>" for a file that is not a readable recording.
class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct IterationSummary {
  std::uint32_t iteration = 0;
  IterationEnd end = IterationEnd::time_limit;
  double duration = 0.0;
};

class Recording {
 public:
  // Throws RecordingError: not a recording, a version newer than kVersion, a header that is not
  // JSON or disagrees with its frame size.
  static Recording read(const std::filesystem::path& path);

  const std::string& header_json() const { return header_json_; }
  const std::string& system() const { return system_; }
  const FrameLayout& layout() const { return layout_; }
  bool training() const { return training_; }
  const std::vector<std::string>& body_names() const { return body_names_; }
  const std::vector<std::string>& signal_names() const { return signal_names_; }

  std::size_t num_frames() const { return num_frames_; }
  double time(std::size_t frame) const;
  std::uint32_t iteration(std::size_t frame) const;
  std::array<float, kFloatsPerBody> body_pose(std::size_t frame, std::size_t body) const;
  std::array<float, kFloatsPerContact> contact(std::size_t frame, std::size_t point) const;
  float position(std::size_t frame, std::size_t k) const;
  double signal(std::size_t frame, std::size_t k) const;

  // The iterations in order, from their end records; an iteration cut short by a crash (frames
  // but no end record) is listed with the time of its last frame and end time_limit.
  const std::vector<IterationSummary>& iterations() const { return iterations_; }
  // Bytes after the last complete record (0 for a complete file).
  std::size_t truncated_bytes() const { return truncated_bytes_; }

 private:
  const std::byte* frame_data(std::size_t frame) const;

  std::string header_json_, system_;
  FrameLayout layout_;
  bool training_ = false;
  std::vector<std::string> body_names_, signal_names_;
  std::vector<std::byte> frames_;  // the frame payloads, back to back
  std::size_t num_frames_ = 0;
  std::vector<IterationSummary> iterations_;
  std::size_t truncated_bytes_ = 0;
};

}  // namespace dyson::runtime::recording
