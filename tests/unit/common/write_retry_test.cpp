// WriteRetry: how a failed DDS write is tried again, with a fake writer, pause and clock.
#include "common/write_retry.hpp"

#include <vector>

#include <gtest/gtest.h>

namespace hfc {
namespace {

/// A writer that fails its first `failures` tries; each try takes `try_time` of the fake clock.
struct FakeWrite {
  explicit FakeWrite(int f = 0, Seconds t = 0.0) : failures(f), try_time(t) {}
  int failures;
  Seconds try_time;
  Seconds clock = 100.0;
  int tries = 0;
  std::vector<Seconds> pauses;

  WriteOutcome run(const WriteRetry& rule = {}) {
    return write_with_retry(
        [&] {
          ++tries;
          clock += try_time;
          return tries > failures;
        },
        [&](Seconds p) {
          pauses.push_back(p);
          clock += p;
        },
        [&] { return clock; }, rule);
  }
};

TEST(WriteRetry, AWriteThatSucceedsIsTriedOnceWithoutAPause) {
  FakeWrite w;
  const WriteOutcome o = w.run();
  EXPECT_TRUE(o.written);
  EXPECT_EQ(o.attempts, 1);
  EXPECT_EQ(w.tries, 1);
  EXPECT_TRUE(w.pauses.empty());
  EXPECT_FALSE(o.blocked);
}

TEST(WriteRetry, TheFirstTwoFailuresAreRetriedAtOnce) {
  FakeWrite w(2);
  const WriteOutcome o = w.run();
  EXPECT_TRUE(o.written);
  EXPECT_EQ(o.attempts, 3);
  EXPECT_TRUE(w.pauses.empty());  // a transient failure: the next try succeeds
}

TEST(WriteRetry, LaterFailuresPauseTwiceAsLongEachTimeUpTo102Ms) {
  FakeWrite w(12);
  const WriteOutcome o = w.run();
  EXPECT_TRUE(o.written);
  EXPECT_EQ(o.attempts, 13);
  const std::vector<Seconds> expected = {800e-6, 1.6e-3, 3.2e-3, 6.4e-3, 12.8e-3, 25.6e-3, 51.2e-3,
                                         102.4e-3, 102.4e-3, 102.4e-3};
  ASSERT_EQ(w.pauses.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(w.pauses[i], expected[i], 1e-12) << "pause " << i;
  EXPECT_NEAR(o.elapsed, 0.1016 + 3 * 0.1024, 1e-9);  // the pauses, on the fake clock
  EXPECT_TRUE(o.blocked);               // a write that took 0.41 s stalled the lockstep: reported
}

TEST(WriteRetry, GivesUpAfter20TriesInAboutASecondWithoutAPauseAfterTheLast) {
  FakeWrite w(1000);
  const WriteOutcome o = w.run();
  EXPECT_FALSE(o.written);
  EXPECT_EQ(o.attempts, 20);
  EXPECT_EQ(w.tries, 20);
  EXPECT_EQ(w.pauses.size(), 17u);  // after tries 3 to 19
  // 0.8 + 1.6 + ... + 51.2 ms, then 102.4 ms after each of tries 10 to 19.
  EXPECT_NEAR(o.elapsed, 0.1016 + 10 * 0.1024, 1e-9);
  EXPECT_FALSE(o.blocked);  // not written: the caller reports the loss, not a block
}

TEST(WriteRetry, AWriteThatBlocksLongerThanTheWarningIsReported) {
  FakeWrite slow(0, 0.25);
  EXPECT_TRUE(slow.run().blocked);
  FakeWrite quick(0, 0.15);
  const WriteOutcome o = quick.run();
  EXPECT_FALSE(o.blocked);
  EXPECT_NEAR(o.elapsed, 0.15, 1e-12);
}

TEST(WriteRetry, AttemptsAreTheCallersChoice) {
  FakeWrite w(1000);
  WriteRetry rule;
  rule.attempts = 3;
  const WriteOutcome o = w.run(rule);
  EXPECT_FALSE(o.written);
  EXPECT_EQ(w.tries, 3);
  ASSERT_EQ(w.pauses.size(), 0u);  // tries 1 and 2 retry at once, and try 3 was the last
}

}  // namespace
}  // namespace hfc
