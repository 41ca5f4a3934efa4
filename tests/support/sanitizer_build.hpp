// Whether the test runs in the Sanitize build (AddressSanitizer + UBSan: build-sanitize/, the
// last stage of `bash scripts/test.sh --full`). There the runtime and the dynamics run several
// times slower, so the long learning tests run a shorter form that still asserts learning, and
// the tests of huge inputs a smaller one that still cannot pass with recursion; the Release
// build keeps the full forms (issue 26: no test over 60 s in either build).
#pragma once

namespace dyson::test_support {

#if defined(__SANITIZE_ADDRESS__)  // GCC
inline constexpr bool kSanitizerBuild = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)  // Clang
inline constexpr bool kSanitizerBuild = true;
#else
inline constexpr bool kSanitizerBuild = false;
#endif
#else
inline constexpr bool kSanitizerBuild = false;
#endif

}  // namespace dyson::test_support
