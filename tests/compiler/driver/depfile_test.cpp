// make_depfile: what Make and Ninja read back as the right file names.
#include "compiler/driver/depfile.hpp"

#include <gtest/gtest.h>

namespace dyson::compiler {
namespace {

TEST(Depfile, ListsEachPrerequisiteOnceAbsolute) {
  const auto text = make_depfile("/out/net.cpp", {"/a/x.dnd", "/a/../a/x.dnd", "/lib/lljc.dnd"});
  ASSERT_TRUE(text);
  EXPECT_EQ(*text, "/out/net.cpp: \\\n  /a/x.dnd \\\n  /lib/lljc.dnd\n");
}

TEST(Depfile, RelativePathsBecomeAbsolute) {
  const auto text = make_depfile("net.cpp", {"x.dnd"});
  ASSERT_TRUE(text);
  const std::string here = std::filesystem::current_path().string();
  EXPECT_EQ(*text, here + "/net.cpp: \\\n  " + here + "/x.dnd\n");
}

// A space would split a name in two, '#' start a comment, '$' a variable.
TEST(Depfile, EscapesWhatMakeAndNinjaWouldReadOtherwise) {
  const auto text = make_depfile("/o", {"/my models/#1 $HOME.dnd"});
  ASSERT_TRUE(text);
  EXPECT_EQ(*text, "/o: \\\n  /my\\ models/\\#1\\ $$HOME.dnd\n");
}

TEST(Depfile, RefusesALineBreak) {
  EXPECT_FALSE(make_depfile("/o", {"/a\nb.dnd"}));
}

}  // namespace
}  // namespace dyson::compiler
