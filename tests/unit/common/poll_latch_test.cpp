// PollLatch: when a node's main thread is woken, and what it acts on.
#include "common/poll_latch.hpp"

#include <gtest/gtest.h>

namespace hfc {
namespace {

struct FakeResult {
  enum class Outcome { kContinue, kExit };
  Outcome outcome = Outcome::kContinue;
  int exit_code = 0;
  Seconds wake_at = 0.0;
};
using Outcome = FakeResult::Outcome;

TEST(PollLatch, WakesTheMainThreadOnlyForADeadlineEarlierThanItsPlan) {
  PollLatch<FakeResult> l;
  l.file({Outcome::kContinue, 0, 10.050}, false);
  EXPECT_DOUBLE_EQ(l.plan(10.0, 0.001, 1e300), 10.001);  // the safety net is sooner
  EXPECT_FALSE(l.file({Outcome::kContinue, 0, 10.002}, false));  // the listener: later than the plan
  EXPECT_TRUE(l.file({Outcome::kContinue, 0, 10.0005}, false));  // earlier: wake up
  EXPECT_DOUBLE_EQ(l.plan(10.0005, 0.001, 1e300), 10.0005);
}

TEST(PollLatch, WakesForADueRecordBatchAndPlansForItsDeadline) {
  PollLatch<FakeResult> l;
  l.file({Outcome::kContinue, 0, 20.0}, false);
  EXPECT_DOUBLE_EQ(l.plan(10.0, 1.0, 10.5), 10.5);
  EXPECT_TRUE(l.file({Outcome::kContinue, 0, 20.0}, true));
}

TEST(PollLatch, TheFirstEndIsKeptAndNothingIsFiledAfterIt) {
  PollLatch<FakeResult> l;
  l.plan(10.0, 0.001, 1e300);
  EXPECT_FALSE(l.ended());
  EXPECT_TRUE(l.file({Outcome::kExit, 3, 10.0}, false));
  EXPECT_TRUE(l.ended());
  EXPECT_FALSE(l.file({Outcome::kExit, 0, 10.0}, true));  // a later poll's result does not replace it
  EXPECT_FALSE(l.file({Outcome::kContinue, 0, 5.0}, true));
  EXPECT_EQ(l.result().exit_code, 3);
  EXPECT_EQ(l.result().outcome, Outcome::kExit);
}

}  // namespace
}  // namespace hfc
