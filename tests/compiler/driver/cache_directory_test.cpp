// The bounded cache directory (compiler/driver/cache_directory.hpp): $DYSON_CACHE_SIZE's sizes,
// least-recently-used eviction of whole entries down to the bound, what trimming leaves alone
// (the entry just written, held entries, writes in progress), and many processes and threads
// writing and reading under a tiny bound at once.
#include "compiler/driver/cache_directory.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/dyson_run.hpp"

namespace dyson::compiler {
namespace {

namespace fs = std::filesystem;
using test_support::read_text;
using test_support::WorkDirectory;

// ---------------------------------------------------------------------------------------------
// $DYSON_CACHE_SIZE

TEST(CacheSize, ReadsBytesAndBinaryUnits) {
  EXPECT_EQ(parse_cache_size("1048576"), 1048576u);
  EXPECT_EQ(parse_cache_size("0"), 0u);
  EXPECT_EQ(parse_cache_size("500M"), 500u << 20);
  EXPECT_EQ(parse_cache_size("2G"), std::uintmax_t{2} << 30);
  EXPECT_EQ(parse_cache_size("2g"), std::uintmax_t{2} << 30);
  EXPECT_EQ(parse_cache_size("1.5G"), std::uintmax_t{3} << 29);
  EXPECT_EQ(parse_cache_size("64KiB"), 64u << 10);
  EXPECT_EQ(parse_cache_size("64kb"), 64u << 10);
  EXPECT_EQ(parse_cache_size("3T"), std::uintmax_t{3} << 40);
  EXPECT_EQ(parse_cache_size("100B"), 100u);
}

TEST(CacheSize, RefusesWhatIsNoSize) {
  for (const char* text : {"", "G", "abc", "-1", "+5", "5X", "1.", ".5G", "1 G", " 1G", "1G ",
                           "5Gi8", "2GG", "99999999999999999999", "20000000T"}) {
    EXPECT_FALSE(parse_cache_size(text)) << "'" << text << "'";
  }
}

// A bad value warns (once, naming it) and keeps the default; a good one is taken.
TEST(CacheSize, TheEnvironmentsBadValueWarnsAndKeepsTheDefault) {
  std::ostringstream warnings;
  ASSERT_EQ(::setenv("DYSON_CACHE_SIZE", "lots", 1), 0);
  EXPECT_EQ(cache_size_limit(warnings), kDefaultCacheSize);
  EXPECT_EQ(cache_size_limit(warnings), kDefaultCacheSize);
  EXPECT_NE(warnings.str().find("dyson: warning: DYSON_CACHE_SIZE='lots' is not a size"),
            std::string::npos)
      << warnings.str();
  EXPECT_EQ(warnings.str().find("warning", warnings.str().find("warning") + 1), std::string::npos)
      << "warned twice: " << warnings.str();
  ASSERT_EQ(::setenv("DYSON_CACHE_SIZE", "3M", 1), 0);
  EXPECT_EQ(cache_size_limit(warnings), 3u << 20);
  ASSERT_EQ(::unsetenv("DYSON_CACHE_SIZE"), 0);
  EXPECT_EQ(cache_size_limit(warnings), kDefaultCacheSize);
}

// ---------------------------------------------------------------------------------------------
// Eviction

// A JIT entry of `bytes` bytes, last used `age` ago.
fs::path jit_entry(const fs::path& root, const std::string& name, std::size_t bytes,
                   std::chrono::hours age) {
  fs::create_directories(root / kJitFolder);
  const fs::path entry = root / kJitFolder / (name + ".o");
  EXPECT_TRUE(write_entry_file(entry, std::string(bytes, 'x')));
  fs::last_write_time(entry, fs::file_time_type::clock::now() - age);
  return entry;
}

// A simulator entry's name, as simulator_build.cpp makes it.
std::string simulator_name(const std::string& system) {
  return system + "-0123456789abcdef01234567";
}

// A simulator entry: a folder of two files, `bytes` in all.
fs::path simulator_entry(const fs::path& root, const std::string& system, std::size_t bytes,
                         std::chrono::hours age) {
  const fs::path entry = root / simulator_name(system);
  fs::create_directories(entry);
  std::ofstream(entry / "network.cpp") << std::string(bytes / 2, 'c');
  std::ofstream(entry / "sim") << std::string(bytes - bytes / 2, 's');
  fs::last_write_time(entry, fs::file_time_type::clock::now() - age);
  return entry;
}

TEST(CacheDirectory, EvictsTheLeastRecentlyUsedFirstAndAHitRefreshes) {
  WorkDirectory work;
  const fs::path root = work.file("cache");
  const auto a = jit_entry(root, "a", 100, std::chrono::hours(5));
  const auto b = simulator_entry(root, "b", 100, std::chrono::hours(4));
  const auto c = jit_entry(root, "c", 100, std::chrono::hours(3));
  const auto d = simulator_entry(root, "d", 100, std::chrono::hours(2));
  mark_used(a);  // a hit: now the most recent

  const CacheDirectory cache(root, 1000);
  const auto result = cache.trim(250);
  EXPECT_EQ(result.evicted, 2u);
  EXPECT_EQ(result.bytes, 200u);
  EXPECT_TRUE(fs::exists(a));
  EXPECT_FALSE(fs::exists(b)) << "the oldest, a folder, is evicted whole";
  EXPECT_FALSE(fs::exists(c));
  EXPECT_TRUE(fs::exists(d));
  EXPECT_EQ(cache.trim(250).evicted, 0u) << "under the bound, nothing goes";
}

TEST(CacheDirectory, AWriteKeepsTheCacheUnderItsBoundButNeverEvictsItself) {
  WorkDirectory work;
  const fs::path root = work.file("cache");
  const CacheDirectory cache(root, 250);
  const auto a = jit_entry(root, "a", 100, std::chrono::hours(3));
  cache.added(a, 100);
  const auto b = jit_entry(root, "b", 100, std::chrono::hours(2));
  cache.added(b, 100);
  EXPECT_TRUE(fs::exists(a) && fs::exists(b)) << "under the bound";
  // Written last but dated oldest (a clock set back): still what is kept.
  const auto c = jit_entry(root, "c", 100, std::chrono::hours(9));
  cache.added(c, 100);
  EXPECT_FALSE(fs::exists(a));
  EXPECT_TRUE(fs::exists(b));
  EXPECT_TRUE(fs::exists(c));
  // An entry larger than the bound alone is kept, and everything else goes.
  const auto big = jit_entry(root, "big", 1000, std::chrono::hours(0));
  cache.added(big, 1000);
  EXPECT_TRUE(fs::exists(big));
  EXPECT_FALSE(fs::exists(b) || fs::exists(c));
}

TEST(CacheDirectory, LeavesHeldEntriesAndWritesInProgressAlone) {
  WorkDirectory work;
  const fs::path root = work.file("cache");
  const auto held = simulator_entry(root, "held", 100, std::chrono::hours(5));
  const auto old = jit_entry(root, "old", 100, std::chrono::hours(4));
  // Another process's write in progress, and one abandoned two days ago by a crash.
  const fs::path writing = partial_path(root / kJitFolder / "new.o");
  std::ofstream(writing) << std::string(100, 'w');
  const fs::path abandoned = partial_path(root / simulator_name("crashed"));
  fs::create_directories(abandoned);
  fs::last_write_time(abandoned, fs::file_time_type::clock::now() - std::chrono::hours(48));

  auto lease = EntryLease::take(held);
  ASSERT_TRUE(lease);
  const CacheDirectory cache(root, 1000);
  const auto result = cache.trim(0);
  EXPECT_EQ(result.bytes, 100u) << "a write in progress is not counted";
  EXPECT_TRUE(fs::exists(held / "sim")) << "a held entry was evicted";
  EXPECT_FALSE(fs::exists(old));
  EXPECT_TRUE(fs::exists(writing));
  EXPECT_FALSE(fs::exists(abandoned));

  lease.reset();
  EXPECT_EQ(cache.trim(0).evicted, 1u);
  EXPECT_FALSE(fs::exists(held));
  EXPECT_FALSE(EntryLease::take(held)) << "an evicted entry is a miss";
}

TEST(CacheDirectory, WriteEntryFileLeavesNothingBehindWhenItCannotWrite) {
  WorkDirectory work;
  EXPECT_FALSE(write_entry_file(work.file("no such folder") / "x.o", "bytes"));
  const fs::path entry = work.file("x.o");
  ASSERT_TRUE(write_entry_file(entry, "bytes"));
  EXPECT_EQ(read_text(entry), "bytes");
  for (const auto& e : fs::directory_iterator(work.file(""))) {
    EXPECT_FALSE(is_partial_name(e.path().filename().string())) << e.path();
  }
}

// ---------------------------------------------------------------------------------------------
// Many writers and readers at once

// An entry's content says its own length and name, so that a reader can tell a whole one.
std::string content(const std::string& name, std::size_t bytes) {
  std::string text = name + ":" + std::to_string(bytes) + ":";
  text.resize(bytes, static_cast<char>('a' + name.size() % 26));
  return text;
}

bool whole(const std::string& name, const std::string& text) {
  const auto colon = text.find(':', name.size() + 1);
  if (!text.starts_with(name + ":") || colon == std::string::npos) return false;
  return text == content(name, std::stoul(text.substr(name.size() + 1, colon - name.size() - 1)));
}

// One worker: writes entries (files in the JIT folder and two-file folders, as a simulator's)
// and reads others'; returns the problems it met.
std::vector<std::string> work_on(const CacheDirectory& cache, int worker, int rounds) {
  std::vector<std::string> problems;
  std::mt19937 random(static_cast<unsigned>(worker));
  const fs::path jit = cache.root() / kJitFolder;
  for (int round = 0; round < rounds; ++round) {
    const std::size_t bytes = 500 + random() % 3000;
    const std::string system = "w" + std::to_string(worker) + "r" + std::to_string(round);
    if (round % 3 == 0) {
      const std::string name = simulator_name(system);
      // A simulator: built in a folder of its own, then renamed into place.
      const fs::path entry = cache.root() / name;
      const fs::path partial = partial_path(entry);
      fs::create_directories(partial);
      std::ofstream(partial / "network.cpp") << content(name, bytes);
      std::ofstream(partial / "sim") << content(name, bytes);
      std::error_code ec;
      fs::rename(partial, entry, ec);
      if (ec) problems.push_back("cannot publish " + name + ": " + ec.message());
      cache.added(entry, 2 * bytes);
    } else {
      const std::string& name = system;
      std::error_code ec;
      fs::create_directories(jit, ec);
      if (!write_entry_file(jit / (name + ".o"), content(name, bytes))) {
        problems.push_back("cannot write " + name);
      }
      cache.added(jit / (name + ".o"), bytes);
    }
    // Read what another worker may have written: whole, or a miss.
    const int other = static_cast<int>(random() % 8);
    // Often the round the other is writing now.
    const int other_round = static_cast<int>(random() % 2 ? round : random() % (round + 1));
    const std::string other_system =
        "w" + std::to_string(other) + "r" + std::to_string(other_round);
    if (other_round % 3 == 0) {
      const std::string other_name = simulator_name(other_system);
      if (const auto lease = EntryLease::take(cache.root() / other_name)) {
        mark_used(cache.root() / other_name);
        // As between a simulator's lookup and its exec: the others trim meanwhile.
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        for (const char* file : {"network.cpp", "sim"}) {
          const std::string text = read_text(cache.root() / other_name / file);
          if (!whole(other_name, text)) problems.push_back("a held folder lost " + other_name);
        }
      }
    } else {
      const std::string& other_name = other_system;
      std::ifstream in(jit / (other_name + ".o"), std::ios::binary);
      if (in) {
        const std::string text((std::istreambuf_iterator<char>(in)),
                               std::istreambuf_iterator<char>());
        if (!whole(other_name, text)) problems.push_back("read a partial " + other_name);
      }
    }
  }
  return problems;
}

// Four processes of two threads each, 16 KB for entries of 0.5 to 7 KB: the bound holds after
// the last write, every read got a whole entry or none, nothing partial is left.
TEST(CacheDirectory, ManyProcessesAndThreadsShareATinyBound) {
  WorkDirectory work;
  const fs::path root = work.file("cache");
  fs::create_directories(root);
  constexpr std::uintmax_t kLimit = 16 << 10;
  const CacheDirectory cache(root, kLimit);
  std::vector<pid_t> children;
  for (int process = 0; process < 4; ++process) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      std::vector<std::string> problems[2];
      std::thread second([&] { problems[1] = work_on(cache, 4 + process, 60); });
      problems[0] = work_on(cache, process, 60);
      second.join();
      int count = 0;
      for (const auto& list : problems) {
        for (const auto& p : list) {
          if (count++ < 5) std::fprintf(stderr, "process %d: %s\n", process, p.c_str());
        }
      }
      std::fflush(stderr);
      ::_exit(count == 0 ? 0 : 1);
    }
    children.push_back(pid);
  }
  for (const pid_t pid : children) {
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "a worker met a problem";
  }
  // A held entry may have kept the last trim above the bound; the next write trims it.
  const fs::path last = root / kJitFolder / "last.o";
  ASSERT_TRUE(write_entry_file(last, content("last", 100)));
  cache.added(last, 100);

  std::uintmax_t total = 0;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const std::string name = e.path().filename().string();
    EXPECT_FALSE(is_partial_name(name)) << "left behind: " << e.path();
    if (!e.is_regular_file() || name.starts_with('.')) continue;
    total += e.file_size();
    const std::string entry = e.path().parent_path().filename() == kJitFolder
                                  ? e.path().stem().string()
                                  : e.path().parent_path().filename().string();
    EXPECT_TRUE(whole(entry, read_text(e.path()))) << e.path();
  }
  EXPECT_LE(total, kLimit);
  EXPECT_GT(total, 0u);
}

// ---------------------------------------------------------------------------------------------
// End to end

std::uintmax_t bytes_of(const fs::path& root) {
  std::uintmax_t total = 0;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.is_regular_file() && !e.path().filename().string().starts_with('.')) {
      total += e.file_size();
    }
  }
  return total;
}

std::size_t entries_in(const fs::path& folder) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(folder)) {
    if (!e.path().filename().string().starts_with('.') && e.path().filename() != kJitFolder) ++n;
  }
  return n;
}

// `dyson run` under a 1-byte bound: every run compiles what it needs again and computes the same;
// the cache keeps at most one entry. A simulator built ahead of time runs though everything else is
// evicted for it, and is evicted as a whole by the next run's code.
TEST(CacheDirectory, DysonRunsUnderATinyBound) {
  WorkDirectory work;
  const fs::path cache = work.file("cache");
  const std::string pendulum = "examples/pendulum/pendulum.dnd";
  ASSERT_EQ(::setenv("DYSON_CACHE_SIZE", "1", 1), 0);
  const auto run = [&](const std::string& trace, std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"--until", "1", "--trace", work.file(trace).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto result = work.run(pendulum, args, cache);
    EXPECT_EQ(result.exit_code, 0) << result.stderr_text;
    EXPECT_EQ(result.stderr_text.find("warning"), std::string::npos) << result.stderr_text;
    return read_text(work.file(trace));
  };
  // (At most one: modules compiled at once may each evict the other, since both are loaded.)
  const std::string first = run("first.csv");
  EXPECT_LE(entries_in(cache / kJitFolder) + entries_in(cache), 1u);
  EXPECT_EQ(run("second.csv"), first);
  EXPECT_LE(entries_in(cache / kJitFolder) + entries_in(cache), 1u);

  const std::string aot = run("aot.csv", {"--aot"});
  EXPECT_EQ(entries_in(cache / kJitFolder), 0u) << "the JIT's code outlived the bound";
  EXPECT_EQ(entries_in(cache), 1u) << "the simulator is not the one entry";
  EXPECT_EQ(aot, first);
  EXPECT_EQ(run("third.csv"), first);
  EXPECT_EQ(entries_in(cache), 0u) << "the simulator outlived the bound";
  EXPECT_LE(entries_in(cache / kJitFolder), 1u);
  EXPECT_LT(bytes_of(cache), 1u << 20);
  ASSERT_EQ(::unsetenv("DYSON_CACHE_SIZE"), 0);
}

}  // namespace
}  // namespace dyson::compiler
