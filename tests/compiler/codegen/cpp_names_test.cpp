// C++ names for names from anywhere: readable for the names DND spells, safe and distinct for any
// other (docs/language.md, "Names from outside DND").
#include "compiler/codegen/cpp_names.hpp"

#include <gtest/gtest.h>

#include <map>
#include <string>

namespace {

using dyson::compiler::codegen::CppNames;

bool is_identifier(const std::string& s) {
  if (s.empty() || (s[0] >= '0' && s[0] <= '9')) return false;
  for (char c : s) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) return false;
  }
  return true;
}

// The names DND spells read as themselves, '.' and '[' as "__".
TEST(CppNames, DndNamesStayReadable) {
  EXPECT_EQ(CppNames::mangle("hold.force"), "hold__force");
  EXPECT_EQ(CppNames::mangle("v[2]"), "v__2");
  EXPECT_EQ(CppNames::mangle("a.b_c[3].d"), "a__b_c__3__d");
  EXPECT_EQ(CppNames::mangle("arm.hinge.q0"), "arm__hinge__q0");
}

// Any other name, a URDF joint's that tries to inject code included, becomes an identifier.
TEST(CppNames, OutsideNamesBecomeIdentifiers) {
  const std::string attack = "arm.a;int pwn=(std::puts(\"pwned\"),0);double b\n#error x\\.q0";
  const std::string name = CppNames::mangle(attack);
  EXPECT_TRUE(is_identifier(name)) << name;
  EXPECT_EQ(CppNames::mangle("arm.left-knee.q0"), "arm__left_2dknee__q0___");
  for (const char* s : {"", "1a", "_x", "a_", "a__b", ".a", "a.", "\xff", "x y", "v[]", "v[2"}) {
    EXPECT_TRUE(is_identifier(CppNames::mangle(s))) << "'" << s << "' -> " << CppNames::mangle(s);
  }
}

// Every string of up to five characters over an alphabet of the troublesome ones gets a
// spelling of its own: the readable and the escaped spellings never meet.
TEST(CppNames, DifferentNamesNeverShareASpelling) {
  const std::string alphabet = "a_.[]1-";
  std::map<std::string, std::string> seen;  // spelling -> name
  std::vector<std::string> level{""};
  for (int length = 0; length <= 5; ++length) {
    std::vector<std::string> next;
    for (const auto& s : level) {
      const std::string spelling = CppNames::mangle(s);
      ASSERT_TRUE(is_identifier(spelling)) << "'" << s << "' -> " << spelling;
      const auto [it, inserted] = seen.emplace(spelling, s);
      ASSERT_TRUE(inserted) << "'" << s << "' and '" << it->second << "' are both " << spelling;
      for (char c : alphabet) next.push_back(s + c);
    }
    level = std::move(next);
  }
}

}  // namespace
