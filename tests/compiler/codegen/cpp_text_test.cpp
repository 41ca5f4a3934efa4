// Outside text in generated C++: string literals, comments and embedded files that no byte can
// end early (docs/language.md, "Names from outside DND").
#include "compiler/codegen/cpp_text.hpp"

#include <gtest/gtest.h>

#include <string>

namespace {

using namespace dyson::compiler::codegen;

std::string all_bytes() {
  std::string s;
  for (int c = 0; c < 256; ++c) s += static_cast<char>(c);
  return s;
}

// A literal holds only printable ASCII, no trigraph, and every quote and backslash escaped.
TEST(CppText, StringLiteralEscapesEveryByte) {
  const std::string literal = cpp_string_literal(all_bytes() + "?\?/\"");
  ASSERT_EQ(literal.front(), '"');
  ASSERT_EQ(literal.back(), '"');
  EXPECT_EQ(literal.find("??"), std::string::npos);
  for (std::size_t i = 1; i + 1 < literal.size(); ++i) {
    const auto c = static_cast<unsigned char>(literal[i]);
    ASSERT_TRUE(c >= 0x20 && c < 0x7f) << "byte " << int(c) << " at " << i;
    if (c == '\\') {
      ++i;  // the escaped character
    } else {
      ASSERT_NE(c, '"') << "an unescaped quote at " << i;
    }
  }
  EXPECT_EQ(cpp_string_literal("a\"b\\c\nd\xc3\xa9"), R"("a\"b\\c\012d\303\251")");
}

// A comment cannot be ended, continued or split by the text it carries.
TEST(CppText, CommentTextCannotEndTheComment) {
  const std::string text = cpp_comment_text(all_bytes() + "*/ end \\");
  EXPECT_EQ(text.find('\n'), std::string::npos);
  EXPECT_EQ(text.find('\r'), std::string::npos);
  EXPECT_EQ(text.find("*/"), std::string::npos);
  EXPECT_NE(text.back(), '\\');
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\\') {
      ASSERT_NE(text[i + 1], '\n');
    }
  }
  EXPECT_EQ(cpp_comment_text("models/arm.urdf"), "models/arm.urdf");
}

// A raw string's delimiter avoids every `)delimiter"` in the text and stays within 16 characters.
TEST(CppText, EmbeddedTextKeepsItsRawDelimiterShort) {
  std::string text = "<robot/>\n";
  for (int k = 0; k < 40; ++k)
    text += ")dyson" + std::string(static_cast<std::size_t>(k), '_') + "\" ";
  for (int k = 0; k < 200; ++k) text += ")dyson" + std::to_string(k) + "\" ";
  const std::string literal = cpp_embedded_text(text);
  ASSERT_EQ(literal.compare(0, 2, "R\""), 0);
  const std::string delimiter = literal.substr(2, literal.find('(') - 2);
  EXPECT_LE(delimiter.size(), 16u);
  EXPECT_EQ(text.find(")" + delimiter + "\""), std::string::npos) << delimiter;
  EXPECT_EQ(literal, "R\"" + delimiter + "(" + text + ")" + delimiter + "\"");
}

// Text with control bytes (a NUL, a carriage return) is embedded as escaped literals instead.
TEST(CppText, EmbeddedTextWithControlBytesIsEscaped) {
  const std::string literal = cpp_embedded_text(std::string("a\r\nb\0c", 6));
  EXPECT_EQ(literal, "\"a\\015\\012\"\n    \"b\\000c\"");
}

}  // namespace
