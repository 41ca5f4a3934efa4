#include "runtime/training/checkpoint.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>
#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <span>
#include <string_view>
#include <vector>

#include "runtime/run_error.hpp"

namespace dyson::runtime::training {
namespace {

constexpr std::string_view magic = "DYSONCKP";

// FNV-1a, 64 bits (Fowler, Noll, Vo): offset basis 14695981039346656037, prime 1099511628211.
std::uint64_t fnv1a64(const unsigned char* data, std::size_t size) {
  std::uint64_t hash = 14695981039346656037ULL;
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= data[i];
    hash *= 1099511628211ULL;
  }
  return hash;
}

// Little-endian whatever the host: bytes by shifts.
class Encoder {
 public:
  void u32(std::uint32_t value) { integer(value, 4); }
  void u64(std::uint64_t value) { integer(value, 8); }
  void f64(double value) { u64(std::bit_cast<std::uint64_t>(value)); }
  void text(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size()));
    bytes.insert(bytes.end(), s.begin(), s.end());
  }
  std::vector<unsigned char> bytes;

 private:
  void integer(std::uint64_t value, int size) {
    for (int i = 0; i < size; ++i) bytes.push_back(static_cast<unsigned char>(value >> (8 * i)));
  }
};

class Decoder {
 public:
  Decoder(std::span<const unsigned char> bytes, const std::string& path)
      : bytes_(bytes), path_(path) {}
  std::uint32_t u32() { return static_cast<std::uint32_t>(integer(4)); }
  std::uint64_t u64() { return integer(8); }
  double f64() { return std::bit_cast<double>(u64()); }
  std::string text() {
    const std::uint32_t size = u32();
    need(size);
    std::string s(reinterpret_cast<const char*>(bytes_.data() + at_), size);
    at_ += size;
    return s;
  }
  void need(std::uint64_t size) const {
    if (size > bytes_.size() - at_) {
      throw RunError(fmt::format("checkpoint '{}' is truncated: {} bytes, the header asks for more",
                                 path_, bytes_.size()));
    }
  }
  std::size_t remaining() const { return bytes_.size() - at_; }

 private:
  std::uint64_t integer(int size) {
    need(static_cast<std::uint64_t>(size));
    std::uint64_t value = 0;
    for (int i = 0; i < size; ++i) {
      value |= static_cast<std::uint64_t>(bytes_[at_ + static_cast<std::size_t>(i)]) << (8 * i);
    }
    at_ += static_cast<std::size_t>(size);
    return value;
  }
  std::span<const unsigned char> bytes_;
  const std::string& path_;
  std::size_t at_ = 0;
};

[[noreturn]] void fail_write(const std::string& path, const std::string& partial, int error) {
  ::unlink(partial.c_str());
  throw RunError(fmt::format("cannot write checkpoint '{}' (as '{}'): {}", path, partial,
                             std::strerror(error)));
}

// The first setting in which two configurations differ, as a message ("n_a is 20 in the
// checkpoint, 16 in this network"), or "" when they are the same. With `learning_changes`, a
// differing learning setting (LearnerSetting::learning) is no difference: it is added to it
// instead, one message each.
std::string first_difference(const std::vector<LearnerSetting>& saved,
                             const std::vector<LearnerSetting>& current,
                             std::vector<std::string>* learning_changes) {
  const std::size_t common = std::min(saved.size(), current.size());
  for (std::size_t k = 0; k < common; ++k) {
    if (saved[k].name != current[k].name) {
      return fmt::format("the checkpoint has {} = {} where this network has {} = {}", saved[k].name,
                         saved[k].value, current[k].name, current[k].value);
    }
    if (saved[k].value != current[k].value) {
      std::string message = fmt::format("{} is {} in the checkpoint, {} in this network",
                                        saved[k].name, saved[k].value, current[k].value);
      if (learning_changes == nullptr || !current[k].learning) return message;
      learning_changes->push_back(std::move(message));
    }
  }
  if (saved.size() > common) {
    return fmt::format("the checkpoint has {} = {}, which this network does not",
                       saved[common].name, saved[common].value);
  }
  if (current.size() > common) {
    return fmt::format("this network has {} = {}, which the checkpoint does not",
                       current[common].name, current[common].value);
  }
  return "";
}

}  // namespace

void save_checkpoint(const std::string& path, Network& network, const TrainingProgress& progress) {
  Encoder out;
  out.bytes.insert(out.bytes.end(), magic.begin(), magic.end());
  out.u32(checkpoint_format_version);
  out.text(network.name());
  out.u64(progress.iterations_completed);
  out.u64(progress.unfailed_streak);
  out.f64(progress.best_duration);
  const std::span<Learner* const> learners = network.learners();
  out.u32(static_cast<std::uint32_t>(learners.size()));
  for (Learner* learner : learners) {
    out.text(learner->name());
    out.u64(learner->weights().size());
    const std::vector<LearnerSetting> settings = learner->configuration();
    out.u32(static_cast<std::uint32_t>(settings.size()));
    for (const LearnerSetting& setting : settings) {
      out.text(setting.name);
      out.text(setting.value);
    }
  }
  for (Learner* learner : learners) {
    for (double w : learner->weights()) out.f64(w);
  }
  out.u64(fnv1a64(out.bytes.data(), out.bytes.size()));

  // As TraceWriter::commit: write, fsync, rename; the old file stays until the rename.
  const std::string partial = path + ".partial";
  const int fd = ::open(partial.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw RunError(fmt::format("cannot create checkpoint '{}': {}", partial, std::strerror(errno)));
  }
  const unsigned char* data = out.bytes.data();
  std::size_t left = out.bytes.size();
  while (left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd);
      fail_write(path, partial, error);
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
  if (::fsync(fd) != 0 && errno != EINVAL) {
    const int error = errno;
    ::close(fd);
    fail_write(path, partial, error);
  }
  if (::close(fd) != 0) fail_write(path, partial, errno);
  if (std::rename(partial.c_str(), path.c_str()) != 0) fail_write(path, partial, errno);
  // The rename itself reaches the disk with the directory.
  std::filesystem::path directory = std::filesystem::path(path).parent_path();
  if (directory.empty()) directory = ".";
  const int dir_fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

TrainingProgress load_checkpoint(const std::string& path, Network& network, std::string* warning,
                                 bool weights_only) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw RunError(fmt::format("cannot read checkpoint '{}': {}", path, std::strerror(errno)));
  }
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                         std::istreambuf_iterator<char>());
  if (bytes.size() < magic.size() + 4 ||
      std::memcmp(bytes.data(), magic.data(), magic.size()) != 0) {
    throw RunError(fmt::format("'{}' is not a Dyson checkpoint", path));
  }
  const std::span<const unsigned char> all(bytes);
  Decoder header(all.subspan(magic.size()), path);
  const std::uint32_t version = header.u32();
  // Version 1 differs only by recording no configurations: still read.
  constexpr std::uint32_t oldest_version = 1;
  if (version < oldest_version || version > checkpoint_format_version) {
    throw RunError(fmt::format(
        "checkpoint '{}' has format version {}; this simulator reads versions {} to {}{}", path,
        version, oldest_version, checkpoint_format_version,
        version > checkpoint_format_version ? " (it is newer)" : ""));
  }
  // Truncation or corruption: the checksum covers everything before it.
  constexpr std::size_t checksum_size = 8;
  if (bytes.size() < magic.size() + 4 + checksum_size) {
    throw RunError(fmt::format("checkpoint '{}' is truncated ({} bytes)", path, bytes.size()));
  }
  const std::size_t body = bytes.size() - checksum_size;
  Decoder trailer(all.subspan(body), path);
  if (trailer.u64() != fnv1a64(bytes.data(), body)) {
    throw RunError(fmt::format(
        "checkpoint '{}' is corrupt or truncated: its checksum does not match its contents", path));
  }

  Decoder in_body(all.first(body).subspan(magic.size() + 4), path);
  const std::string network_name = in_body.text();
  if (network_name != network.name()) {
    throw RunError(fmt::format("checkpoint '{}' is for network '{}', not '{}'", path, network_name,
                               network.name()));
  }
  TrainingProgress progress;
  progress.iterations_completed = in_body.u64();
  progress.unfailed_streak = in_body.u64();
  progress.best_duration = in_body.f64();
  const std::span<Learner* const> learners = network.learners();
  const std::uint32_t count = in_body.u32();
  // Each learner takes at least its name's length and its weight count (and, from version 2,
  // its setting count): a count the file cannot hold is refused before it sizes anything.
  in_body.need(std::uint64_t{count} * (version < 2 ? 12 : 16));
  std::vector<std::string> names;
  std::vector<std::uint64_t> sizes;
  std::vector<std::vector<LearnerSetting>> configurations(count);
  for (std::uint32_t i = 0; i < count; ++i) {
    names.push_back(in_body.text());
    sizes.push_back(in_body.u64());
    if (version < 2) continue;
    const std::uint32_t settings = in_body.u32();
    in_body.need(std::uint64_t{settings} * 8);  // each at least two lengths
    for (std::uint32_t k = 0; k < settings; ++k) {
      std::string name = in_body.text();
      configurations[i].push_back({std::move(name), in_body.text()});
    }
  }
  const auto list = [](const auto& items) {
    std::string text;
    for (const auto& item : items) text += (text.empty() ? "'" : ", '") + std::string(item) + "'";
    return text.empty() ? std::string("none") : text;
  };
  std::vector<std::string> network_names;
  for (Learner* learner : learners) network_names.emplace_back(learner->name());
  if (names != network_names) {
    throw RunError(fmt::format("checkpoint '{}' has the learners {}; network '{}' has {}", path,
                               list(names), network.name(), list(network_names)));
  }
  if (version >= 2) {
    std::vector<std::string> changes;
    for (std::size_t i = 0; i < learners.size(); ++i) {
      const std::size_t before = changes.size();
      const std::string difference = first_difference(
          configurations[i], learners[i]->configuration(), weights_only ? &changes : nullptr);
      if (!difference.empty()) {
        throw RunError(
            fmt::format("checkpoint '{}': learner '{}': {}", path, names[i], difference));
      }
      for (std::size_t k = before; k < changes.size(); ++k) {
        changes[k] = fmt::format("learner '{}': {}", names[i], changes[k]);
      }
    }
    if (!changes.empty() && warning != nullptr) {
      std::string joined;
      for (const std::string& change : changes) joined += (joined.empty() ? "" : "; ") + change;
      *warning = fmt::format(
          "checkpoint '{}': the weights load, but they were learnt with other learning settings: "
          "{}",
          path, joined);
    }
  } else if (warning != nullptr && !learners.empty()) {
    *warning = fmt::format(
        "checkpoint '{}' is of format version 1, which records no learner configuration: its "
        "learners' names and sizes match, the rest (inputs, n_a, seed, ...) is not checked; save "
        "it again to record it",
        path);
  }
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < learners.size(); ++i) {
    if (sizes[i] != learners[i]->weights().size()) {
      throw RunError(
          fmt::format("checkpoint '{}': learner '{}' has {} weights there, but {} in network '{}'",
                      path, names[i], sizes[i], learners[i]->weights().size(), network.name()));
    }
    total += sizes[i];
  }
  if (total > in_body.remaining() / 8 || in_body.remaining() != total * 8) {
    throw RunError(
        fmt::format("checkpoint '{}' holds {} bytes of weights, not the {} its header lists", path,
                    in_body.remaining(), total * 8));
  }
  // Everything matches: only now are the network's weights overwritten.
  for (Learner* learner : learners) {
    for (double& w : learner->weights()) w = in_body.f64();
  }
  return progress;
}

}  // namespace dyson::runtime::training
