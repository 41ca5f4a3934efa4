#include "compiler/driver/cache_directory.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace dyson::compiler {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view kPartialMark = ".partial.";
// The file whose flock serialises trimming and which holds the estimated total.
constexpr std::string_view kUsageFile = ".usage";
// A write takes seconds (a simulator's compile, minutes); a partial name older than this was
// left by a process that crashed.
constexpr auto kAbandoned = std::chrono::hours(24);
// mark_used()'s resolution: finer buys nothing for a cache that turns over in days.
constexpr auto kUseResolution = std::chrono::hours(1);

// Retries a system call that a signal interrupted.
template <typename Call>
int retrying(Call call) {
  int r = 0;
  do r = call();
  while (r < 0 && errno == EINTR);
  return r;
}

class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

// The exclusive lock on the cache directory, and the estimate it guards.
class UsageLock {
 public:
  explicit UsageLock(const fs::path& root)
      : fd_(::open((root / kUsageFile).c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666)) {
    locked_ = fd_.get() >= 0 && retrying([&] { return ::flock(fd_.get(), LOCK_EX); }) == 0;
  }
  ~UsageLock() {
    if (locked_) ::flock(fd_.get(), LOCK_UN);
  }
  UsageLock(const UsageLock&) = delete;
  UsageLock& operator=(const UsageLock&) = delete;

  bool locked() const { return locked_; }

  // Nullopt when unknown (a new directory, a damaged file): the caller counts.
  std::optional<std::uintmax_t> estimate() const {
    char text[32];
    const ssize_t n = ::pread(fd_.get(), text, sizeof text, 0);
    if (n <= 0) return std::nullopt;
    std::uintmax_t value = 0;
    const auto [end, ec] = std::from_chars(text, text + n, value);
    if (ec != std::errc() || end == text) return std::nullopt;
    return value;
  }
  void record(std::uintmax_t bytes) const {
    const std::string text = std::to_string(bytes) + "\n";
    if (::ftruncate(fd_.get(), 0) != 0) return;
    [[maybe_unused]] const ssize_t n = ::pwrite(fd_.get(), text.data(), text.size(), 0);
  }

 private:
  FileDescriptor fd_;
  bool locked_ = false;
};

// flock excludes the threads of this process from each other as well (one open file
// description each), but not where it is emulated by POSIX locks (NFS): this does.
std::mutex trimming;

struct Entry {
  fs::path path;
  std::uintmax_t bytes = 0;
  fs::file_time_type used;
};

std::uintmax_t folder_bytes(const fs::path& folder) {
  std::uintmax_t bytes = 0;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code size_ec;
    if (it->is_regular_file(size_ec)) {
      const auto size = it->file_size(size_ec);
      if (!size_ec) bytes += size;
    }
  }
  return bytes;
}

// Deletes what `path` holds, file or folder, once it is out of the cache's names.
void remove_aside(const fs::path& path) {
  std::error_code ec;
  const fs::path aside = partial_path(path);
  if (fs::rename(path, aside, ec); !ec) fs::remove_all(aside, ec);
}

// Whether `name` is one of the entries Dyson writes (a folder `<system>-<24 hex digits>` in the
// cache directory, simulator_build.cpp; a file `<key>.o` in its JIT folder, object_cache.cpp),
// so that what else the directory holds (it is whatever $DYSON_CACHE_DIR says) is never deleted.
bool is_entry_name(std::string_view name, bool top) {
  if (!top) return name.size() > 2 && name.ends_with(".o");
  constexpr std::size_t kHash = 24;
  if (name.size() <= kHash + 1 || name[name.size() - kHash - 1] != '-') return false;
  return std::all_of(name.end() - kHash, name.end(),
                     [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); });
}

// The entries of `folder` (the cache directory, `top`, or its JIT folder) appended to `out`;
// abandoned writes are deleted on the way.
void list_entries(const fs::path& folder, bool top, std::vector<Entry>& out) {
  std::error_code ec;
  const auto now = fs::file_time_type::clock::now();
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    std::error_code entry_ec;
    const auto status = it->symlink_status(entry_ec);
    if (entry_ec) continue;  // gone meanwhile
    if (top && name == kJitFolder && fs::is_directory(status)) {
      list_entries(it->path(), false, out);
      continue;
    }
    const auto partial = name.find(kPartialMark);
    if (!is_entry_name(std::string_view(name).substr(0, partial), top)) continue;
    const auto used = fs::last_write_time(it->path(), entry_ec);
    if (entry_ec) continue;
    if (partial != std::string::npos) {
      if (now - used > kAbandoned) fs::remove_all(it->path(), entry_ec);
      continue;
    }
    if (top ? fs::is_directory(status) : fs::is_regular_file(status)) {
      const auto bytes = top ? folder_bytes(it->path()) : it->file_size(entry_ec);
      out.push_back({it->path(), entry_ec ? 0 : bytes, used});
    }
  }
}

// Evicts `entry` unless a process holds it: false then.
bool evict(const fs::path& entry) {
  const FileDescriptor fd(::open(entry.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW));
  if (fd.get() < 0) return errno == ENOENT;  // gone already; a symlink or no access: kept
  if (retrying([&] { return ::flock(fd.get(), LOCK_EX | LOCK_NB); }) != 0) return false;
  // Renamed aside while the lock is ours: a lease taken meanwhile finds the name gone.
  remove_aside(entry);
  return true;
}

TrimResult trim_locked(const UsageLock& lock, const fs::path& root, std::uintmax_t target,
                       const fs::path& keep) {
  std::vector<Entry> entries;
  list_entries(root, true, entries);
  TrimResult result;
  for (const auto& e : entries) result.bytes += e.bytes;
  if (result.bytes > target) {
    std::sort(entries.begin(), entries.end(),
              [](const Entry& a, const Entry& b) { return a.used < b.used; });
    const fs::path kept = keep.lexically_normal();
    for (const auto& e : entries) {
      if (result.bytes <= target) break;
      if (e.path.lexically_normal() == kept || !evict(e.path)) continue;
      result.bytes -= e.bytes;
      ++result.evicted;
    }
  }
  lock.record(result.bytes);
  return result;
}

}  // namespace

fs::path cache_directory() {
  if (const char* d = std::getenv("DYSON_CACHE_DIR"); d && *d) return d;
  if (const char* d = std::getenv("XDG_CACHE_HOME"); d && *d) return fs::path(d) / "dyson";
  if (const char* home = std::getenv("HOME"); home && *home) {
    return fs::path(home) / ".cache" / "dyson";
  }
  return fs::temp_directory_path() / "dyson-cache";
}

std::optional<std::uintmax_t> parse_cache_size(std::string_view text) {
  const char* const begin = text.data();
  const char* const end = begin + text.size();
  std::uintmax_t whole = 0;
  auto [p, ec] = std::from_chars(begin, end, whole);
  if (ec != std::errc() || p == begin) return std::nullopt;
  // The fraction's digits, kept as a numerator over 10^digits (at most 9 of them count).
  std::uintmax_t fraction = 0;
  std::uintmax_t denominator = 1;
  if (p != end && *p == '.') {
    ++p;
    if (p == end || !std::isdigit(static_cast<unsigned char>(*p))) return std::nullopt;
    for (; p != end && std::isdigit(static_cast<unsigned char>(*p)); ++p) {
      if (denominator < 1'000'000'000) {
        fraction = fraction * 10 + static_cast<std::uintmax_t>(*p - '0');
        denominator *= 10;
      }
    }
  }
  std::uintmax_t unit = 1;
  std::string_view suffix(p, static_cast<std::size_t>(end - p));
  if (!suffix.empty()) {
    const char u = static_cast<char>(std::tolower(static_cast<unsigned char>(suffix[0])));
    const std::string_view units = "kmgt";
    if (const auto k = units.find(u); k != std::string_view::npos) {
      unit = std::uintmax_t{1} << (10 * (k + 1));
      suffix.remove_prefix(1);
      if (!suffix.empty() && (suffix[0] == 'i' || suffix[0] == 'I')) suffix.remove_prefix(1);
    }
    if (suffix == "B" || suffix == "b") suffix.remove_prefix(1);
    if (!suffix.empty()) return std::nullopt;
  }
  if (whole > UINTMAX_MAX / unit) return std::nullopt;
  // unit <= 2^40 and fraction < 10^9 < 2^30: the product fits.
  return whole * unit + fraction * unit / denominator;
}

std::uintmax_t cache_size_limit(std::ostream& warnings) {
  const char* text = std::getenv("DYSON_CACHE_SIZE");
  if (!text || !*text) return kDefaultCacheSize;
  if (const auto size = parse_cache_size(text)) return *size;
  static std::once_flag warned;
  std::call_once(warned, [&] {
    warnings << "dyson: warning: DYSON_CACHE_SIZE='" << text
             << "' is not a size (a number of bytes, or one with a unit, as in 500M or 2G); "
                "the cache keeps to the default, 1G\n";
  });
  return kDefaultCacheSize;
}

fs::path partial_path(const fs::path& entry) {
  static std::atomic<unsigned> counter{0};
  fs::path p = entry;
  p += std::string(kPartialMark) + std::to_string(::getpid()) + "." + std::to_string(counter++);
  return p;
}

bool is_partial_name(std::string_view file_name) {
  return file_name.find(kPartialMark) != std::string_view::npos;
}

bool write_entry_file(const fs::path& entry, std::string_view bytes) {
  const fs::path partial = partial_path(entry);
  std::error_code ec;
  {
    const FileDescriptor fd(::open(partial.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644));
    if (fd.get() < 0) return false;
    for (std::size_t done = 0; done < bytes.size();) {
      const ssize_t n = ::write(fd.get(), bytes.data() + done, bytes.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        fs::remove(partial, ec);
        return false;
      }
      done += static_cast<std::size_t>(n);
    }
  }
  fs::rename(partial, entry, ec);
  if (ec) fs::remove(partial, ec);
  return !ec;
}

void mark_used(const fs::path& entry) {
  std::error_code ec;
  const auto used = fs::last_write_time(entry, ec);
  if (ec || fs::file_time_type::clock::now() - used < kUseResolution) return;
  [[maybe_unused]] const int r = ::utimensat(AT_FDCWD, entry.c_str(), nullptr, 0);  // now
}

EntryLease::~EntryLease() {
  if (fd_ >= 0) ::close(fd_);  // which releases the lock
}

EntryLease::EntryLease(EntryLease&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

EntryLease& EntryLease::operator=(EntryLease&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

std::optional<EntryLease> EntryLease::take(const fs::path& entry) {
  EntryLease lease(::open(entry.c_str(), O_RDONLY | O_CLOEXEC));
  if (!lease.held()) return std::nullopt;
  // Waits only while a trim decides about this entry (it never blocks holding the lock).
  if (retrying([&] { return ::flock(lease.fd_, LOCK_SH); }) != 0) return std::nullopt;
  // The entry may have been evicted between the open and the lock: then the name is gone, or
  // holds another entry since.
  struct stat held {};
  struct stat named {};
  if (::fstat(lease.fd_, &held) != 0 || ::stat(entry.c_str(), &named) != 0 ||
      held.st_dev != named.st_dev || held.st_ino != named.st_ino) {
    return std::nullopt;
  }
  return lease;
}

CacheDirectory::CacheDirectory(fs::path root, std::uintmax_t limit)
    : root_(std::move(root)), limit_(limit) {}

void CacheDirectory::added(const fs::path& entry, std::uintmax_t bytes) const {
  const std::lock_guard<std::mutex> guard(trimming);
  const UsageLock lock(root_);
  if (!lock.locked()) return;
  const auto estimate = lock.estimate();
  if (estimate && *estimate + bytes <= limit_) {
    lock.record(*estimate + bytes);
    return;
  }
  // To 90% of the bound, so that the next writes do not scan again at once.
  trim_locked(lock, root_, limit_ - limit_ / 10, entry);
}

TrimResult CacheDirectory::trim(std::uintmax_t target, const fs::path& keep) const {
  const std::lock_guard<std::mutex> guard(trimming);
  const UsageLock lock(root_);
  if (!lock.locked()) return {};
  return trim_locked(lock, root_, target, keep);
}

CacheDirectory default_cache() {
  std::error_code ec;
  fs::path root = fs::absolute(cache_directory(), ec);
  if (ec) root = cache_directory();
  return CacheDirectory(std::move(root), cache_size_limit(std::cerr));
}

}  // namespace dyson::compiler
