// Appends a recording's records to its file (docs/recording.md). Each record goes out in one
// write(2) as soon as it is given, with nothing buffered in the process, so that a run that
// crashes or is killed leaves a file that opens up to its last complete record. (The trace,
// written whole or not at all, is atomic instead; a recording is meant to be watched while
// it grows and after a crash.)
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace dyson::runtime::recording {

class RecordingWriter {
 public:
  // Creates (or truncates) PATH and writes the preamble and the header (padded with spaces to a
  // multiple of 8 bytes). Throws RunError with the path and strerror if it cannot.
  RecordingWriter(std::string path, std::string_view header_json);
  // A resumed training run (--resume) goes on with the recording its first part wrote: when PATH
  // starts with the very same preamble and header, everything after the end record of iteration
  // `after_iteration` (the checkpoint's last) is cut off (the frames of an iteration a crash
  // interrupted, which is run again) and records are appended from there. A PATH that does not
  // exist is created as by the constructor; one with another header is an error (RunError), so
  // that nothing recorded is lost.
  static RecordingWriter continuing(std::string path, std::string_view header_json,
                                    std::uint32_t after_iteration);
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;
  RecordingWriter(RecordingWriter&& other) noexcept;

  // Writes one whole record (its tag and length included). Allocates nothing. Throws RunError.
  void append(std::span<const std::byte> record);
  // Syncs and closes the file (a later append() is an error).
  void close();

  const std::string& path() const { return path_; }
  std::size_t bytes() const { return bytes_; }

 private:
  RecordingWriter() = default;
  static std::string preamble(std::string_view header_json);
  void write_all(const std::byte* data, std::size_t size);
  [[noreturn]] void fail(const char* what, int error) const;

  std::string path_;
  int fd_ = -1;
  std::size_t bytes_ = 0;
};

}  // namespace dyson::runtime::recording
