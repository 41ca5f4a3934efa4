// Runs a test body on a thread with a small stack: code that recursed over the depth of its
// input would overflow it. Shared by the parser's tests and the long-chain tests.
#pragma once

#include <gtest/gtest.h>
#include <pthread.h>

#include <cstddef>
#include <functional>

namespace dyson::compiler::testing {

constexpr std::size_t kSmallStack = std::size_t{2} << 20;  // a quarter of the usual 8 MiB

// AddressSanitizer's redzones and its -O1 make frames several times larger (the parser's X3
// frames about eightfold): under ASan the stacks grow by that factor, the same depth in proportion.
#if defined(__SANITIZE_ADDRESS__)
constexpr std::size_t kSanitizerStackFactor = 8;
#else
constexpr std::size_t kSanitizerStackFactor = 1;
#endif

inline void on_small_stack(std::size_t bytes, const std::function<void()>& body) {
  pthread_attr_t attributes;
  ASSERT_EQ(pthread_attr_init(&attributes), 0);
  ASSERT_EQ(pthread_attr_setstacksize(&attributes, bytes * kSanitizerStackFactor), 0);
  pthread_t thread;
  auto run = [](void* f) -> void* {
    (*static_cast<const std::function<void()>*>(f))();
    return nullptr;
  };
  ASSERT_EQ(pthread_create(&thread, &attributes, run, const_cast<std::function<void()>*>(&body)),
            0);
  pthread_join(thread, nullptr);
  pthread_attr_destroy(&attributes);
}

}  // namespace dyson::compiler::testing
