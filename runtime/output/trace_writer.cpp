#include "runtime/output/trace_writer.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>

#include "runtime/output/number_text.hpp"
#include "runtime/run_error.hpp"

namespace dyson::runtime::output {
namespace {

// A column's current value, a boolean as 0 or 1.
double value_of(const SignalInfo& column) {
  return column.type == SignalType::boolean ? (*static_cast<const bool*>(column.value) ? 1.0 : 0.0)
                                            : *static_cast<const double*>(column.value);
}

// Rows are batched into one write(2) per megabyte: a 10 s run at 1 kHz with a handful of signals
// is a few writes.
constexpr std::size_t buffer_size = std::size_t{1} << 20;

}  // namespace

TraceWriter::TraceWriter(std::string path, std::span<const SignalInfo> columns,
                         bool iteration_column)
    : path_(std::move(path)),
      partial_path_(path_ + ".partial"),
      columns_(columns.begin(), columns.end()),
      skipped_(columns_.size()),
      iteration_column_(iteration_column) {
  // Each value: at most max_double_chars, plus a separator; then the newline; and an iteration
  // number of at most 20 characters with its separator.
  row_capacity_ = (columns_.size() + 1) * (max_double_chars + 1) + 1 + 21;
  std::string header = iteration_column_ ? "iteration,time" : "time";
  for (const SignalInfo& column : columns_) {
    header += ',';
    header += column.name;
  }
  header += '\n';
  buffer_.resize(std::max(buffer_size, header.size() + row_capacity_));

  fd_ = ::open(partial_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw RunError(fmt::format("cannot create trace '{}' (as '{}'): {}", path_, partial_path_,
                               std::strerror(errno)));
  }
  std::memcpy(buffer_.data(), header.data(), header.size());
  used_ = header.size();
}

TraceWriter::~TraceWriter() {
  if (!committed_) discard();
}

void TraceWriter::write_row(double time) {
  const auto current = [&](std::size_t c) { return value_of(columns_[c]); };
  if (calls_++ % interval_ != 0) {
    // Skipped, but kept aside (copies, no formatting): if the run stops on an error before the
    // next row, keep_last_row() writes this one, the last good step.
    last_time_skipped_ = time;
    for (std::size_t c = 0; c < columns_.size(); ++c) skipped_[c] = current(c);
    has_skipped_ = true;
    return;
  }
  has_skipped_ = false;
  append_row(time, current);
}

void TraceWriter::write_event_row(double time) {
  // A row skipped before the event is older than this one: keep_last_row() no longer needs it.
  has_skipped_ = false;
  append_row(time, [&](std::size_t c) { return value_of(columns_[c]); });
}

void TraceWriter::keep_last_row() {
  if (!has_skipped_) return;
  has_skipped_ = false;
  append_row(last_time_skipped_, [&](std::size_t c) { return skipped_[c]; });
}

template <typename Value>
void TraceWriter::append_row(double time, const Value& value) {
  if (buffer_.size() - used_ < row_capacity_) flush();
  char* out = buffer_.data() + used_;
  if (iteration_column_) {
    out = std::to_chars(out, out + 20, iteration_).ptr;
    *out++ = ',';
  }
  out = write_double(out, time);
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    *out++ = ',';
    const double v = value(c);
    if (columns_[c].type == SignalType::boolean) {
      *out++ = v != 0.0 ? '1' : '0';
    } else {
      out = write_double(out, v);
    }
  }
  *out++ = '\n';
  used_ = static_cast<std::size_t>(out - buffer_.data());
  ++rows_;
  last_time_ = time;
  last_iteration_ = iteration_;
}

void TraceWriter::flush() {
  const char* data = buffer_.data();
  std::size_t left = used_;
  while (left > 0) {
    const ssize_t written = ::write(fd_, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      fail("cannot write trace", errno);
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
  used_ = 0;
}

void TraceWriter::commit() {
  flush();
  // Sync before the rename, so that after a crash PATH holds either the old file or the whole
  // new one, never a renamed but empty or truncated one.
  if (::fsync(fd_) != 0 && errno != EINVAL) fail("cannot write trace", errno);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) fail("cannot write trace", errno);
  if (std::rename(partial_path_.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    discard();
    throw RunError(fmt::format("cannot rename trace '{}' to '{}': {}", partial_path_, path_,
                               std::strerror(error)));
  }
  committed_ = true;
}

void TraceWriter::fail(const char* what, int error) {
  discard();
  throw RunError(
      fmt::format("{} '{}' (as '{}'): {}", what, path_, partial_path_, std::strerror(error)));
}

void TraceWriter::discard() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(partial_path_.c_str());
}

}  // namespace dyson::runtime::output
