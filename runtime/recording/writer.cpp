#include "runtime/recording/writer.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>
#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <vector>

#include "runtime/recording/format.hpp"
#include "runtime/run_error.hpp"

namespace dyson::runtime::recording {

static_assert(std::endian::native == std::endian::little,
              "recordings are little-endian; a big-endian writer would have to swap bytes");

RecordingWriter::RecordingWriter(std::string path, std::string_view header_json)
    : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) fail("cannot create", errno);
  const std::size_t header_bytes = round_up_to_8(header_json.size());
  if (header_bytes > UINT32_MAX) throw RunError("recording header larger than 4 GiB");
  std::vector<std::byte> preamble(kPreambleBytes + header_bytes, std::byte{' '});
  std::memcpy(preamble.data(), kMagic, sizeof kMagic);
  const std::uint32_t words[2] = {kVersion, static_cast<std::uint32_t>(header_bytes)};
  std::memcpy(preamble.data() + 8, words, sizeof words);
  std::memcpy(preamble.data() + kPreambleBytes, header_json.data(), header_json.size());
  write_all(preamble.data(), preamble.size());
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
