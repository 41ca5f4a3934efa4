// base64 against RFC 4648's test vectors, both ways.
#include "runtime/recording/base64.hpp"

#include <gtest/gtest.h>

namespace dyson::runtime::recording {
namespace {

// RFC 4648's test vectors.
TEST(Base64, EncodesRfc4648Vectors) {
  EXPECT_EQ(base64_encode(""), "");
  EXPECT_EQ(base64_encode("f"), "Zg==");
  EXPECT_EQ(base64_encode("fo"), "Zm8=");
  EXPECT_EQ(base64_encode("foo"), "Zm9v");
  EXPECT_EQ(base64_encode("foob"), "Zm9vYg==");
  EXPECT_EQ(base64_encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64_encode("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64_encode(std::string("\xff\x00\xfe", 3)), "/wD+");
}

// Decoding inverts encoding for every length and byte value; bad text is refused.
TEST(Base64, DecodesWhatItEncodes) {
  std::string bytes;
  for (int n = 0; n < 300; ++n) {
    EXPECT_EQ(base64_decode(base64_encode(bytes)), bytes) << n;
    bytes += static_cast<char>(n * 37 % 256);
  }
  EXPECT_EQ(base64_decode("Zm9vYmE"), "fooba");  // padding left out
  EXPECT_EQ(base64_decode("Zm9v!mFy"), std::nullopt);
  EXPECT_EQ(base64_decode("Zg==Zg=="), std::nullopt);
}

}  // namespace
}  // namespace dyson::runtime::recording
