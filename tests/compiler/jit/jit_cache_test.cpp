// The JIT's cache of compiled code (compiler/jit/object_cache.hpp), through `dyson run` as a user
// meets it: a second run of an unchanged network loads the code compiled by the first (no new
// entry, the same trace); an edit compiles anew (new entries, another trace); damaged entries
// are compiled again rather than loaded.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <string>

#include "tests/support/dyson_run.hpp"

namespace {

namespace fs = std::filesystem;
using dyson::test_support::read_text;
using dyson::test_support::WorkDirectory;

// The entries of the JIT's cache, by name and modification time.
std::set<std::string> entries(const fs::path& cache) {
  std::set<std::string> names;
  if (!fs::exists(cache / "jit")) return names;
  for (const auto& e : fs::directory_iterator(cache / "jit")) {
    names.insert(e.path().filename().string() + "@" +
                 std::to_string(fs::last_write_time(e.path()).time_since_epoch().count()));
  }
  return names;
}

void write(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

TEST(JitCache, AnUnchangedNetworkIsLoadedAndAnEditedOneCompiled) {
  WorkDirectory work;
  const fs::path cache = work.file("cache");
  const fs::path source = work.file("pendulum.dnd");
  fs::copy_file(fs::path(DYSON_SOURCE_DIR) / "examples/pendulum/pendulum.urdf",
                work.file("pendulum.urdf"));
  const std::string text = read_text(fs::path(DYSON_SOURCE_DIR) / "examples/pendulum/pendulum.dnd");
  write(source, text);
  const auto run = [&](const std::string& trace) {
    const auto result =
        work.run(source.string(), {"--until", "1", "--trace", work.file(trace).string()}, cache);
    EXPECT_EQ(result.exit_code, 0) << result.stderr_text;
    return read_text(work.file(trace));
  };

  const std::string first = run("first.csv");
  const auto compiled = entries(cache);
  ASSERT_FALSE(compiled.empty()) << "the first run cached nothing";

  const std::string second = run("second.csv");
  EXPECT_EQ(entries(cache), compiled) << "an unchanged network was compiled again";
  EXPECT_EQ(second, first);

  // Another gain: other code, other entries, another trace.
  const std::string edited_text =
      std::string(text).replace(text.find("gain: real = 50"), 15, "gain: real = 80");
  ASSERT_NE(edited_text, text);
  write(source, edited_text);
  const std::string edited = run("edited.csv");
  std::set<std::string> added;  // the edited network's entries
  for (const auto& e : entries(cache)) {
    if (!compiled.count(e)) added.insert(e.substr(0, e.find('@')));
  }
  EXPECT_FALSE(added.empty()) << "the edited network was not compiled";
  EXPECT_NE(edited, first);

  // Damaged entries are no entries: the run compiles again, computes the same and mends them.
  for (const auto& e : fs::directory_iterator(cache / "jit")) write(e.path(), "not an object");
  EXPECT_EQ(run("damaged.csv"), edited);
  for (const auto& name : added) {
    EXPECT_NE(read_text(cache / "jit" / name), "not an object") << name;
  }
}

}  // namespace
