// `dyson run --watch` as a student uses it: a run, then a new run after each save of the DND
// file (written in place, or by an editor's rename) or of a file it imports; a syntax error is
// reported with its location and the watch goes on; Ctrl-C ends it with status 130.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <string>
#include <thread>

#include "tests/support/dyson_run.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using dyson::test_support::read_text;

// Waits up to `seconds` for `done`.
bool wait_for(const std::function<bool()>& done, double seconds = 120) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return done();
}

// Saves as editors do: a new file renamed over the old one.
void save(const fs::path& path, const std::string& text) {
  std::ofstream(path.string() + ".tmp") << text;
  fs::rename(path.string() + ".tmp", path);
}

std::string last_line(const fs::path& path) {
  std::string text = read_text(path);
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return text.substr(text.rfind('\n') + 1);
}

std::string system_text(const std::string& k) {
  return "import \"gains.dnd\";\nsystem W(k: real = " + k +
         ") {\n  instance g = Twice()(u = k);\n  output x: real = g.y;\n}\n";
}

TEST(WatchCommand, RunsAgainAfterEachSaveUntilInterrupted) {
  dyson::test_support::WorkDirectory work;
  const fs::path dnd = work.file("w.dnd"), lib = work.file("gains.dnd"), trace = work.file("t.csv");
  save(lib, "module Twice {\n  input u: real;\n  output y: real = 2 * u;\n}\n");
  save(dnd, system_text("1"));
  ASSERT_EQ(setenv("DYSON_CACHE_DIR", DYSON_TEST_CACHE_DIR, 1), 0);
  const std::string out = work.file("out.txt").string(), err = work.file("err.txt").string();
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&files, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> words{DYSON_EXECUTABLE, "run",  dnd.string(), "--watch",
                                 "--until",        "0.01", "--trace",    trace.string(),
                                 "--signals",      "x"};
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, argv[0], &files, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&files);
  const auto shows = [&](const std::string& row) {
    return [&, row] { return fs::exists(trace) && last_line(trace) == row; };
  };

  EXPECT_TRUE(wait_for(shows("0.01,2"))) << read_text(err);
  save(dnd, system_text("2.5"));  // the system's file
  EXPECT_TRUE(wait_for(shows("0.01,5"))) << read_text(err);
  save(lib, "module Twice {\n  input u: real;\n  output y: real = 3 * u;\n}\n");  // an import
  EXPECT_TRUE(wait_for(shows("0.01,7.5"))) << read_text(err);
  save(dnd, system_text("2.5") + "oops\n");  // a mistake: reported, and the watch goes on
  const std::regex located("w\\.dnd:[0-9]+:[0-9]+: error");
  EXPECT_TRUE(wait_for([&] { return std::regex_search(read_text(err), located); }))
      << read_text(err);
  save(dnd, system_text("4"));
  EXPECT_TRUE(wait_for(shows("0.01,12"))) << read_text(err);

  ASSERT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), 130) << read_text(err);
  EXPECT_NE(read_text(err).find("watching 2 files"), std::string::npos) << read_text(err);
}

}  // namespace
