// Appends a recording's records to its file (docs/recording.md). Each record goes out in one
// write(2) as soon as it is given, with nothing buffered in the process, so that a run that
// crashes or is killed leaves a file that opens up to its last complete record. (The trace,
// written whole or not at all, is atomic instead; a recording is meant to be watched while
// it grows and after a crash.)
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>

namespace dyson::runtime::recording {

class RecordingWriter {
 public:
  // Creates (or truncates) PATH and writes the preamble and the header (padded with spaces to a
  // multiple of 8 bytes). Throws RunError with the path and strerror if it cannot.
  RecordingWriter(std::string path, std::string_view header_json);
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  // Writes one whole record (its tag and length included). Allocates nothing. Throws RunError.
  void append(std::span<const std::byte> record);
  // Syncs and closes the file (a later append() is an error).
  void close();

  const std::string& path() const { return path_; }
  std::size_t bytes() const { return bytes_; }

 private:
  void write_all(const std::byte* data, std::size_t size);
  [[noreturn]] void fail(const char* what, int error) const;

  std::string path_;
  int fd_ = -1;
  std::size_t bytes_ = 0;
};

}  // namespace dyson::runtime::recording
