#include <atomic>
#include <cstdio>
#include <stdexcept>

#include <gtest/gtest.h>

#include "omni_description/guarded_thread.hpp"

namespace {

TEST(GuardedThread, RunsTheBodyAndJoinsNormally) {
  std::atomic<bool> ran{false}, failed{false};
  std::thread t = omni_description::guardedThread("ok", [&] { ran = true; }, [&] { failed = true; });
  t.join();
  EXPECT_TRUE(ran);
  EXPECT_FALSE(failed);
}

TEST(GuardedThreadDeathTest, AnExceptionRunsTheHandlerAndExitsWithOne) {
  EXPECT_EXIT(
      {
        std::thread t = omni_description::guardedThread(
            "grab", [] { throw std::runtime_error("camera gone"); },
            [] { std::fprintf(stderr, "handler: stop sent\n"); });
        t.join();
        std::_Exit(0);  // not reached: the failure exits first
      },
      ::testing::ExitedWithCode(omni_description::kGuardedThreadExitCode),
      "thread 'grab' failed: camera gone(.|\n)*handler: stop sent");
}

TEST(GuardedThreadDeathTest, ANonStandardExceptionToo) {
  EXPECT_EXIT(
      {
        std::thread t = omni_description::guardedThread("odd", [] { throw 42; }, nullptr);
        t.join();
        std::_Exit(0);
      },
      ::testing::ExitedWithCode(1), "thread 'odd' failed: unknown exception");
}

TEST(GuardedThreadDeathTest, AThrowingHandlerStillExits) {
  EXPECT_EXIT(
      {
        std::thread t = omni_description::guardedThread(
            "h", [] { throw std::runtime_error("first"); },
            [] { throw std::runtime_error("second"); });
        t.join();
        std::_Exit(0);
      },
      ::testing::ExitedWithCode(1), "failure handler threw too: second");
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  // Threads are started inside the death tests: re-exec instead of fork alone.
  ::testing::FLAGS_gtest_death_test_style = "threadsafe";
  return RUN_ALL_TESTS();
}
