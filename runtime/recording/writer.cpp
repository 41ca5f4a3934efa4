#include "runtime/recording/writer.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>
#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

#include "runtime/recording/format.hpp"
#include "runtime/run_error.hpp"

namespace dyson::runtime::recording {

static_assert(std::endian::native == std::endian::little,
              "recordings are little-endian; a big-endian writer would have to swap bytes");

std::string RecordingWriter::preamble(std::string_view header_json) {
  const std::size_t header_bytes = round_up_to_8(header_json.size());
  if (header_bytes > UINT32_MAX) throw RunError("recording header larger than 4 GiB");
  std::string bytes(kPreambleBytes + header_bytes, ' ');
  std::memcpy(bytes.data(), kMagic, sizeof kMagic);
  const std::uint32_t words[2] = {kVersion, static_cast<std::uint32_t>(header_bytes)};
  std::memcpy(bytes.data() + 8, words, sizeof words);
  std::memcpy(bytes.data() + kPreambleBytes, header_json.data(), header_json.size());
  return bytes;
}

RecordingWriter::RecordingWriter(std::string path, std::string_view header_json)
    : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) fail("cannot create", errno);
  const std::string bytes = preamble(header_json);
  write_all(reinterpret_cast<const std::byte*>(bytes.data()), bytes.size());
}

RecordingWriter::RecordingWriter(RecordingWriter&& other) noexcept
    : path_(std::move(other.path_)), fd_(other.fd_), bytes_(other.bytes_) {
  other.fd_ = -1;
}

RecordingWriter RecordingWriter::continuing(std::string path, std::string_view header_json,
                                            std::uint32_t after_iteration) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return RecordingWriter(std::move(path), header_json);
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string expected = preamble(header_json);
  if (file.compare(0, expected.size(), expected) != 0) {
    throw RunError(fmt::format(
        "--record '{}': the recording there is not of this run (another network, model or "
        "signals), so resuming cannot continue it; record to another file",
        path));
  }
  // Keep the records up to the end record of `after_iteration`.
  std::size_t keep = expected.size();
  for (std::size_t at = keep; file.size() - at >= kRecordHeadBytes;) {
    std::uint32_t head[2];
    std::memcpy(head, file.data() + at, sizeof head);
    if (head[1] > file.size() - at - kRecordHeadBytes) break;
    const std::size_t end = at + kRecordHeadBytes + head[1];
    if (static_cast<RecordTag>(head[0]) == RecordTag::iteration_end && head[1] >= 4) {
      std::uint32_t iteration = 0;
      std::memcpy(&iteration, file.data() + at + kRecordHeadBytes, sizeof iteration);
      if (iteration <= after_iteration) keep = end;
      if (iteration >= after_iteration) break;
    }
    at = end;
  }
  RecordingWriter writer;
  writer.path_ = std::move(path);
  writer.fd_ = ::open(writer.path_.c_str(), O_WRONLY | O_CLOEXEC);
  if (writer.fd_ < 0) writer.fail("cannot open", errno);
  if (::ftruncate(writer.fd_, static_cast<off_t>(keep)) != 0 ||
      ::lseek(writer.fd_, 0, SEEK_END) < 0) {
    writer.fail("cannot continue", errno);
  }
  writer.bytes_ = keep;
  return writer;
}

RecordingWriter::~RecordingWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void RecordingWriter::append(std::span<const std::byte> record) {
  if (fd_ < 0) throw RunError(fmt::format("recording '{}' is already closed", path_));
  write_all(record.data(), record.size());
}

void RecordingWriter::write_all(const std::byte* data, std::size_t size) {
  while (size > 0) {
    const ssize_t written = ::write(fd_, data, size);
    if (written < 0) {
      if (errno == EINTR) continue;
      fail("cannot write", errno);
    }
    data += written;
    size -= static_cast<std::size_t>(written);
    bytes_ += static_cast<std::size_t>(written);
  }
}

void RecordingWriter::close() {
  if (fd_ < 0) return;
  const int fd = fd_;
  fd_ = -1;
  if (::fsync(fd) != 0 && errno != EINVAL) {
    const int error = errno;
    ::close(fd);
    fail("cannot write", error);
  }
  if (::close(fd) != 0) fail("cannot write", errno);
}

void RecordingWriter::fail(const char* what, int error) const {
  throw RunError(fmt::format("{} recording '{}': {}", what, path_, std::strerror(error)));
}

}  // namespace dyson::runtime::recording
