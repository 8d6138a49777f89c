// ConsolePacer: the monitor console's redraws and its steps/s, on a fake clock.
#include "monitor/console_pacer.hpp"

#include <gtest/gtest.h>

namespace hfc::monitor {
namespace {

TEST(ConsolePacer, RedrawsAtMostOncePerPeriodHoweverOftenTheLoopPasses) {
  ConsolePacer p({0.25, 1.0}, 10.0);
  int draws = 0;
  std::uint64_t recorded = 0;
  for (Seconds t = 10.0; t < 12.0 - 1e-9; t += 0.0003) draws += p.due(t, ++recorded) ? 1 : 0;  // a step each pass
  EXPECT_GE(draws, 7);  // 2 s at a 0.25 s period: 7 (the first after 0.25 s), never one per step
  EXPECT_LE(draws, 8);
}

TEST(ConsolePacer, TheRateIsOverAWindowOfASecondNotOverOneRedraw) {
  ConsolePacer p({0.25, 1.0}, 0.0);
  // Redraws every 0.3 s; the swarm records in bursts (a 64-step batch lands or not between redraws).
  const std::uint64_t recorded[] = {0, 64, 128, 640, 704, 1280, 1344, 1408};  // at 0.3, 0.6, ..., 2.4 s
  double shown[8];
  for (int k = 0; k < 8; ++k) {
    ASSERT_TRUE(p.due(0.3 * (k + 1), recorded[k]));
    shown[k] = p.rate();
  }
  EXPECT_EQ(shown[0], 0.0);  // no window has completed before 1 s
  EXPECT_EQ(shown[2], 0.0);
  EXPECT_NEAR(shown[3], 640.0 / 1.2, 1e-9);  // the first window: 0 to 1.2 s
  // Over single redraws the rate would read 213, 1,920 and 213 steps/s: it holds instead.
  EXPECT_EQ(shown[4], shown[3]);
  EXPECT_EQ(shown[5], shown[3]);
  EXPECT_EQ(shown[6], shown[3]);
  EXPECT_NEAR(shown[7], (1408.0 - 640.0) / 1.2, 1e-9);  // the next window: 1.2 to 2.4 s
}

TEST(ConsolePacer, AStalledSwarmShowsZeroAfterItsNextWindow) {
  ConsolePacer p({0.25, 1.0}, 0.0);
  EXPECT_TRUE(p.due(0.3, 300));
  EXPECT_TRUE(p.due(1.1, 1100));
  EXPECT_NEAR(p.rate(), 1000.0, 1e-9);
  EXPECT_TRUE(p.due(1.5, 1100));  // stalled: still the last window's rate
  EXPECT_NEAR(p.rate(), 1000.0, 1e-9);
  EXPECT_TRUE(p.due(2.2, 1100));
  EXPECT_EQ(p.rate(), 0.0);
}

TEST(ConsolePacer, TheLineViewsPrintPeriodIsItsRedraw) {
  ConsolePacer p({2.0, 1.0}, 0.0);
  EXPECT_FALSE(p.due(1.9, 100));
  EXPECT_TRUE(p.due(2.1, 200));
  EXPECT_NEAR(p.rate(), 200.0 / 2.1, 1e-9);  // a window longer than rate_window: its own length
  EXPECT_FALSE(p.due(4.0, 300));
  EXPECT_TRUE(p.due(4.2, 400));
  EXPECT_NEAR(p.rate(), 1000.0 / 10.5, 1e-9);
}

}  // namespace
}  // namespace hfc::monitor
