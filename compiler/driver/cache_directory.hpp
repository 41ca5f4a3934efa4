// The cache directory that `dyson build`'s and `--aot`'s simulators (simulator_build.hpp) and
// the JIT's object files (jit/object_cache.hpp) share, kept to a bounded size: where it is, how
// an entry is written (beside, then renamed) and marked as used, and the trimming that evicts the
// least recently used entries once the total passes the bound ($DYSON_CACHE_SIZE, 1 GiB).
//
// Many processes use it at once (a sweep's `dyson run` cells, several sweeps, a shared folder):
// - Readers take no lock. An entry evicted between finding and opening it is a miss; a file
//   that is opened (or mapped) when it is unlinked stays readable.
// - An entry is published by one rename, and evicted by one rename aside (then deleted), so
//   its name always holds a whole entry or nothing; names with ".partial." are writes in
//   progress (or evictions), which trimming leaves alone until they are a day old (a crash).
// - Only Dyson's entries are counted and evicted (simulator folders `<system>-<hash>`, object
//   files in the JIT folder): whatever else the directory holds is left alone.
// - Trimming runs after a write, under an exclusive flock on the directory's `.usage` file,
//   which also holds the total the last trim counted plus what was written since: a write
//   scans the directory only when that estimate passes the bound, and the scan trims to 90% of
//   it, so that the next writes do not scan again at once.
// - An entry one process still needs (a simulator between its lookup and its exec, or for a
//   whole sweep) is held by an EntryLease, a shared flock on it; trimming skips held entries.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string_view>

namespace dyson::compiler {

// $DYSON_CACHE_DIR, else $XDG_CACHE_HOME/dyson, else ~/.cache/dyson.
std::filesystem::path cache_directory();

// The folder of the cache directory that holds the JIT's object files; every other folder in
// the cache directory is one simulator (an entry as a whole).
inline constexpr std::string_view kJitFolder = "jit";

inline constexpr std::uintmax_t kDefaultCacheSize = std::uintmax_t{1} << 30;

// A size as $DYSON_CACHE_SIZE gives it: a number of bytes, or a number (with a fraction, if
// wanted) and a binary unit K, M, G or T (1K = 1024 bytes; "KiB", "MB" and lower case read the
// same). Nullopt for anything else (empty, negative, an unknown unit, too large).
std::optional<std::uintmax_t> parse_cache_size(std::string_view text);

// The bound of the cache: $DYSON_CACHE_SIZE, or kDefaultCacheSize when it is unset; when it is
// not a size, a warning on `warnings` (once per process) and kDefaultCacheSize.
std::uintmax_t cache_size_limit(std::ostream& warnings);

// A name beside `entry` to write it under, unique to this process and call; trimming leaves it
// alone.
std::filesystem::path partial_path(const std::filesystem::path& entry);

// True for names partial_path() makes (a write in progress) and for evictions in progress.
bool is_partial_name(std::string_view file_name);

// Writes `bytes` to the file `entry` under a partial name, then renames it into place, so that
// a reader finds all of it or nothing. False (and nothing left behind) when it cannot.
bool write_entry_file(const std::filesystem::path& entry, std::string_view bytes);

// A hit: makes `entry` the most recently used (its modification time, since access times are
// unreliable under relatime), at most once an hour, as relatime does, so that a sweep's
// thousands of hits do not each write to the disk. Errors (a read-only cache) are ignored.
void mark_used(const std::filesystem::path& entry);

// A shared flock on an entry (file or folder), held while the process needs it: trimming does
// not evict an entry that is held. Move-only; the lock goes with the object.
class EntryLease {
 public:
  EntryLease() = default;
  ~EntryLease();
  EntryLease(EntryLease&& other) noexcept;
  EntryLease& operator=(EntryLease&& other) noexcept;
  EntryLease(const EntryLease&) = delete;
  EntryLease& operator=(const EntryLease&) = delete;

  bool held() const { return fd_ >= 0; }

  // Holds `entry`; nullopt if it does not exist (or no longer: evicted meanwhile, a miss).
  static std::optional<EntryLease> take(const std::filesystem::path& entry);

 private:
  explicit EntryLease(int fd) : fd_(fd) {}
  int fd_ = -1;
};

struct TrimResult {
  std::uintmax_t bytes = 0;  // the entries' total afterwards
  std::size_t evicted = 0;   // entries deleted
};

// One cache directory and its bound.
class CacheDirectory {
 public:
  CacheDirectory(std::filesystem::path root, std::uintmax_t limit);

  const std::filesystem::path& root() const { return root_; }
  std::uintmax_t limit() const { return limit_; }

  // After `entry` (of `bytes`) was published: adds it to the estimate and, once that passes
  // the bound, trims (keeping `entry`). Errors are ignored: the cache only saves time.
  void added(const std::filesystem::path& entry, std::uintmax_t bytes) const;

  // Counts the entries and, if they pass `target` bytes, deletes the least recently used ones
  // (except `keep` and held ones) until they do not. Takes the lock; records the total.
  TrimResult trim(std::uintmax_t target, const std::filesystem::path& keep = {}) const;

 private:
  std::filesystem::path root_;
  std::uintmax_t limit_;
};

// The cache directory with the bound of the environment (warnings on std::cerr).
CacheDirectory default_cache();

}  // namespace dyson::compiler
