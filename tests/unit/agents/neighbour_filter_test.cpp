#include "agents/neighbour_filter.hpp"

#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

namespace hfc::agents {
namespace {

constexpr double kStep = 1e-3;  // [s]

/// A distinct error per (neighbour, step), so that tests can tell which one was held.
VirtualError error_of(int id, std::int64_t s) {
  const double v = static_cast<double>(id) + 1e-4 * static_cast<double>(s);
  return {Vec3(v, -v, 0.5 * v), Vec3(0.1 * v, 0.0, -0.1 * v)};
}

/// UAV 3 hearing UAV 2 (a_32 = 1) and UAV 4 (a_34 = 0.5), as in a bidirectional ring.
std::vector<InNeighbour> two_neighbours() { return {{1, 1.0}, {3, 0.5}}; }

/// One step as the runners do it: ask, deliver what was not dropped, take the inputs.
std::span<const NeighbourError> run_step(NeighbourFilter& f, std::int64_t k) {
  for (size_t j = 0; j < f.size(); ++j) {
    const auto w = f.want(j, k);
    if (w.step >= 0 && !w.dropped) f.deliver(j, w.step, error_of(f.neighbour_id(j), w.step));
  }
  return f.inputs(k);
}

void expect_error_eq(const VirtualError& a, const VirtualError& b) {
  EXPECT_EQ(a.delta_x_bar, b.delta_x_bar);
  EXPECT_EQ(a.delta_v_bar, b.delta_v_bar);
}

TEST(NeighbourFilter, NamesNeighboursByOneBasedId) {
  NeighbourFilter f(3, two_neighbours(), FaultsConfig{}, kStep);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f.neighbour_id(0), 2);
  EXPECT_EQ(f.neighbour_id(1), 4);
}

TEST(NeighbourFilter, UsesTheDeliveredErrorWithItsWeight) {
  // Given no faults, When both neighbours deliver step 0, Then Eq (14) gets both, weighted a_ij.
  NeighbourFilter f(3, two_neighbours(), FaultsConfig{}, kStep);
  const auto w = f.want(0, 0);
  EXPECT_EQ(w.step, 0);
  EXPECT_FALSE(w.dropped);
  const auto in = run_step(f, 0);
  ASSERT_EQ(in.size(), 2u);
  EXPECT_EQ(in[0].weight, 1.0);
  EXPECT_EQ(in[1].weight, 0.5);
  expect_error_eq(in[0].error, error_of(2, 0));
  expect_error_eq(in[1].error, error_of(4, 0));
  EXPECT_EQ(f.age_steps(0, 0), 0);
  EXPECT_EQ(f.counts(0).stale_steps, 0u);
}

TEST(NeighbourFilter, NeighbourWithoutAnyErrorIsLeftOut) {
  NeighbourFilter f(3, two_neighbours(), FaultsConfig{}, kStep);
  f.deliver(1, 0, error_of(4, 0));
  const auto in = f.inputs(0);
  ASSERT_EQ(in.size(), 1u);
  EXPECT_EQ(in[0].weight, 0.5);
  EXPECT_EQ(f.counts(0).stale_steps, 1u);
  EXPECT_EQ(f.counts(1).stale_steps, 0u);
  EXPECT_GT(f.age_steps(0, 0), 1000000);  // "large when none"
}

TEST(NeighbourFilter, HoldsTheLastErrorWhileFreshThenDropsItAfterStaleAfter) {
  // Given stale_after = 0.5 s (500 steps) and a last delivery at step 100, Then the error of step 100 is
  // used up to step 600 (age 500) and the neighbour is out of Eq (14) from step 601.
  FaultsConfig faults;
  faults.stale_after = 0.5;
  NeighbourFilter f(3, {{1, 1.0}}, faults, kStep);
  for (std::int64_t k = 0; k <= 100; ++k) run_step(f, k);
  for (std::int64_t k = 101; k <= 600; ++k) {
    const auto in = f.inputs(k);
    ASSERT_EQ(in.size(), 1u) << k;
    expect_error_eq(in[0].error, error_of(2, 100));
  }
  EXPECT_EQ(f.age_steps(0, 600), 500);
  EXPECT_EQ(f.counts(0).stale_steps, 0u);
  for (std::int64_t k = 601; k <= 700; ++k) ASSERT_TRUE(f.inputs(k).empty()) << k;
  EXPECT_EQ(f.counts(0).stale_steps, 100u);
}

TEST(NeighbourFilter, RejoinsAtOnceWhenErrorsResume) {
  FaultsConfig faults;
  faults.stale_after = 0.01;  // 10 steps
  NeighbourFilter f(3, {{1, 1.0}}, faults, kStep);
  run_step(f, 0);
  for (std::int64_t k = 1; k <= 50; ++k) f.inputs(k);
  EXPECT_EQ(f.counts(0).stale_steps, 40u);  // steps 11..50
  const auto in = run_step(f, 51);
  ASSERT_EQ(in.size(), 1u);
  expect_error_eq(in[0].error, error_of(2, 51));
  EXPECT_EQ(f.counts(0).stale_steps, 40u);
}

TEST(NeighbourFilter, NeverGoesBackInTime) {
  NeighbourFilter f(3, {{1, 1.0}}, FaultsConfig{}, kStep);
  f.deliver(0, 5, error_of(2, 5));
  f.deliver(0, 3, error_of(2, 3));  // a late sample of an older step
  f.deliver(0, 5, error_of(9, 9));  // a duplicate of the held step
  const auto in = f.inputs(5);
  ASSERT_EQ(in.size(), 1u);
  expect_error_eq(in[0].error, error_of(2, 5));
}

TEST(NeighbourFilter, InjectedBlackoutHoldsThenDropsOutThenRejoins) {
  // Given a blackout [0.1, 0.2) s on edge 2 -> 3 and stale_after = 0.05 s, When the runner delivers only
  // what is not dropped, Then steps 100..199 are dropped, the error of step 99 is used to step 149, the
  // neighbour is out for steps 150..199 (50 steps) and back at step 200.  Edge 4 -> 3 is unaffected.
  FaultsConfig faults;
  faults.stale_after = 0.05;
  faults.edges[{2, 3}].blackouts = {{0.1, 0.2}};
  NeighbourFilter f(3, two_neighbours(), faults, kStep);
  for (std::int64_t k = 0; k < 300; ++k) {
    const bool dropped = f.want(0, k).dropped;  // the runner asks once per step...
    ASSERT_EQ(dropped, k >= 100 && k < 200) << k;
    for (size_t j = 0; j < f.size(); ++j) {
      // ...and delivers what was not dropped (asking again for step k returns the same decision).
      const auto w = f.want(j, k);
      if (!w.dropped) f.deliver(j, w.step, error_of(f.neighbour_id(j), w.step));
    }
    const auto in = f.inputs(k);
    if (k >= 150 && k < 200) {
      ASSERT_EQ(in.size(), 1u) << k;
      EXPECT_EQ(in[0].weight, 0.5);
    } else {
      ASSERT_EQ(in.size(), 2u) << k;
      expect_error_eq(in[0].error, error_of(2, k >= 100 && k < 150 ? 99 : k));
    }
  }
  const auto c = f.counts(0);
  EXPECT_EQ(c.injected.dropped_blackout, 100u);
  EXPECT_EQ(c.injected.dropped(), 100u);
  EXPECT_EQ(c.stale_steps, 50u);
  EXPECT_EQ(f.counts(1).stale_steps, 0u);
  EXPECT_EQ(f.counts(1).injected.dropped(), 0u);
}

TEST(NeighbourFilter, DelayedEdgeWantsTheErrorOfStepKMinusD) {
  // Given delay_steps = 20 on 2 -> 3, Then step k wants step k - 20: none exists before step 20 (the
  // neighbour is out meanwhile), and from then on the delivered error of k - 20 has age 0.
  FaultsConfig faults;
  faults.edges[{2, 3}].delay_steps = 20;
  NeighbourFilter f(3, two_neighbours(), faults, kStep);
  EXPECT_EQ(f.want(0, 5).step, -15);
  EXPECT_FALSE(f.want(0, 5).dropped);
  EXPECT_EQ(f.want(1, 5).step, 5);  // the other edge has no delay
  for (std::int64_t k = 0; k < 20; ++k) EXPECT_EQ(run_step(f, k).size(), 1u) << k;
  EXPECT_EQ(f.counts(0).stale_steps, 20u);
  for (std::int64_t k = 20; k < 100; ++k) {
    EXPECT_EQ(f.want(0, k).step, k - 20);
    const auto in = run_step(f, k);
    ASSERT_EQ(in.size(), 2u);
    expect_error_eq(in[0].error, error_of(2, k - 20));
    EXPECT_EQ(f.age_steps(0, k), 0);
  }
  EXPECT_EQ(f.counts(0).stale_steps, 20u);
}

TEST(NeighbourFilter, DelayedEdgeMeasuresStalenessAgainstTheWantedStep) {
  // Given delay 20 and stale_after 10 ms, a last delivery of step 30 (wanted at k = 50) is fresh to k = 60.
  FaultsConfig faults;
  faults.stale_after = 0.01;
  faults.edges[{2, 3}].delay_steps = 20;
  NeighbourFilter f(3, {{1, 1.0}}, faults, kStep);
  f.deliver(0, 30, error_of(2, 30));
  EXPECT_EQ(f.age_steps(0, 50), 0);
  EXPECT_EQ(f.inputs(60).size(), 1u);
  EXPECT_EQ(f.age_steps(0, 60), 10);
  EXPECT_TRUE(f.inputs(61).empty());
}

TEST(NeighbourFilter, IidDropsOnAnEdgeAreCountedAndShortGapsAreBridged) {
  // Given 20 % i.i.d. loss and stale_after 0.5 s, Then about a fifth of the steps are dropped and
  // the neighbour never leaves Eq (14): a 500-step run of losses has probability 0.2^500.
  FaultsConfig faults;
  faults.seed = 7;
  faults.edges[{2, 3}].drop = 0.2;
  NeighbourFilter f(3, {{1, 1.0}}, faults, kStep);
  std::int64_t first_delivery = -1;
  for (std::int64_t k = 0; k < 10000; ++k) {
    const auto n = run_step(f, k).size();
    if (first_delivery < 0 && n == 1) first_delivery = k;
    if (first_delivery >= 0) {
      ASSERT_EQ(n, 1u) << k;
    }
  }
  const auto c = f.counts(0);
  EXPECT_EQ(c.injected.decided, 10000u);
  EXPECT_NEAR(static_cast<double>(c.injected.dropped_iid), 2000.0, 5 * 40.0);  // sd sqrt(1e4 0.16) = 40
  // Out of Eq (14) only before the first delivery (steps lost at the very start).
  ASSERT_GE(first_delivery, 0);
  EXPECT_LT(first_delivery, 10);
  EXPECT_EQ(c.stale_steps, static_cast<std::uint64_t>(first_delivery));
}

}  // namespace
}  // namespace hfc::agents
