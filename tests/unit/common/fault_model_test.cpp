#include "common/fault_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

namespace hfc {
namespace {

constexpr double kStep = 1e-3;  // the paper's t_step [s]

/// The decisions of steps 0 .. n-1, queried in step order.
std::vector<bool> decisions(LinkFaults& f, std::int64_t n) {
  std::vector<bool> d(static_cast<size_t>(n));
  for (std::int64_t k = 0; k < n; ++k) d[static_cast<size_t>(k)] = f.dropped(k);
  return d;
}

std::int64_t count_true(const std::vector<bool>& d) {
  std::int64_t c = 0;
  for (bool b : d) c += b ? 1 : 0;
  return c;
}

/// Mean length of the runs of consecutive drops.
double mean_run_length(const std::vector<bool>& d) {
  std::int64_t runs = 0, dropped = 0;
  for (size_t k = 0; k < d.size(); ++k) {
    if (!d[k]) continue;
    ++dropped;
    if (k == 0 || !d[k - 1]) ++runs;
  }
  return runs == 0 ? 0.0 : static_cast<double>(dropped) / static_cast<double>(runs);
}

FaultSpec iid(double p) {
  FaultSpec s;
  s.drop = p;
  return s;
}

TEST(FaultUniform, IsAPureFunctionOfSeedStreamAndStep) {
  // Given the same (seed, stream, step), Then the same number; changing any one changes it.
  const double u = fault_uniform(7, edge_stream(2, 3), 12345);
  EXPECT_EQ(u, fault_uniform(7, edge_stream(2, 3), 12345));
  EXPECT_NE(u, fault_uniform(8, edge_stream(2, 3), 12345));
  EXPECT_NE(u, fault_uniform(7, edge_stream(3, 2), 12345));
  EXPECT_NE(u, fault_uniform(7, edge_stream(2, 3), 12346));
}

TEST(FaultUniform, LiesInTheUnitIntervalWithMeanOneHalf) {
  // 1e5 samples of U[0, 1): mean 1/2 with standard deviation 1/sqrt(12 n) = 9.1e-4.
  const int n = 100000;
  double sum = 0.0, lo = 1.0, hi = 0.0;
  for (int k = 0; k < n; ++k) {
    const double u = fault_uniform(1, state_stream(4), k);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  EXPECT_NEAR(sum / n, 0.5, 5 * 9.1e-4);
  EXPECT_LT(lo, 1e-3);
  EXPECT_GT(hi, 1.0 - 1e-3);
}

TEST(FaultStreams, AreDistinctPerLinkAndDirection) {
  EXPECT_NE(edge_stream(1, 2), edge_stream(2, 1));
  EXPECT_NE(edge_stream(1, 2), command_stream(1));
  EXPECT_NE(command_stream(3), state_stream(3));
  EXPECT_NE(command_stream(3), command_stream(4));
}

TEST(LinkFaults, DefaultAndEmptySpecNeverDrop) {
  LinkFaults none;
  EXPECT_FALSE(none.active());
  LinkFaults empty(FaultSpec{}, 1, edge_stream(1, 2), kStep);
  EXPECT_FALSE(empty.active());
  for (std::int64_t k = 0; k < 1000; ++k) {
    ASSERT_FALSE(none.dropped(k));
    ASSERT_FALSE(empty.dropped(k));
  }
  EXPECT_EQ(none.counts().dropped(), 0u);
  EXPECT_EQ(none.delay_steps(), 0);
}

TEST(LinkFaults, SameSeedAndStreamGiveTheSameDecisions) {
  // Given two links built alike, When each decides 10000 steps, Then they agree step by step.
  LinkFaults a(iid(0.3), 42, edge_stream(2, 3), kStep), b(iid(0.3), 42, edge_stream(2, 3), kStep);
  const auto da = decisions(a, 10000), db = decisions(b, 10000);
  EXPECT_EQ(da, db);
  EXPECT_GT(count_true(da), 0);
}

TEST(LinkFaults, DifferentStreamsOrSeedsDecideDifferently) {
  // Given p = 0.5, two independent streams disagree on about half of the steps.
  const std::int64_t n = 10000;
  LinkFaults a(iid(0.5), 42, edge_stream(2, 3), kStep), b(iid(0.5), 42, edge_stream(3, 4), kStep),
      c(iid(0.5), 43, edge_stream(2, 3), kStep);
  const auto da = decisions(a, n), db = decisions(b, n), dc = decisions(c, n);
  std::int64_t ab = 0, ac = 0;
  for (size_t k = 0; k < da.size(); ++k) {
    ab += da[k] != db[k] ? 1 : 0;
    ac += da[k] != dc[k] ? 1 : 0;
  }
  // Binomial(n, 1/2): mean 5000, standard deviation 50.
  EXPECT_NEAR(static_cast<double>(ab), 5000.0, 250.0);
  EXPECT_NEAR(static_cast<double>(ac), 5000.0, 250.0);
}

TEST(LinkFaults, IidDropRateIsCloseToP) {
  // Given p = 0.2 over 1e5 steps, Then the drop count is Binomial(1e5, 0.2): mean 20000, sd 126.5;
  // allow 5 sd.
  const std::int64_t n = 100000;
  LinkFaults f(iid(0.2), 7, edge_stream(1, 2), kStep);
  const auto d = decisions(f, n);
  const auto dropped = count_true(d);
  EXPECT_NEAR(static_cast<double>(dropped), 20000.0, 5 * 126.5);
  EXPECT_EQ(f.counts().decided, static_cast<std::uint64_t>(n));
  EXPECT_EQ(f.counts().dropped_iid, static_cast<std::uint64_t>(dropped));
  EXPECT_EQ(f.counts().dropped_burst, 0u);
  EXPECT_EQ(f.counts().dropped_blackout, 0u);
  // i.i.d.: runs of losses are short, mean 1 / (1 - p) = 1.25.
  EXPECT_NEAR(mean_run_length(d), 1.25, 0.05);
}

TEST(LinkFaults, ProbabilityZeroNeverDropsAndOneAlwaysDrops) {
  // Given p = 0 on an otherwise active link (a delay makes it active), Then nothing is dropped;
  // given p = 1, everything is.
  FaultSpec zero = iid(0.0);
  zero.delay_steps = 3;
  LinkFaults z(zero, 5, edge_stream(1, 2), kStep), one(iid(1.0), 5, edge_stream(1, 2), kStep);
  ASSERT_TRUE(z.active());
  EXPECT_EQ(z.delay_steps(), 3);
  const auto dz = decisions(z, 20000), d1 = decisions(one, 20000);
  EXPECT_EQ(count_true(dz), 0);
  EXPECT_EQ(count_true(d1), 20000);
  EXPECT_EQ(one.counts().dropped_iid, 20000u);
}

TEST(LinkFaults, NegativeStepsAreNeverDropped) {
  LinkFaults f(iid(1.0), 5, edge_stream(1, 2), kStep);
  EXPECT_FALSE(f.dropped(-1));
  EXPECT_TRUE(f.dropped(0));
}

TEST(LinkFaults, BlackoutWindowIsHalfOpenInSteps) {
  // Given [2.0, 3.5) and [0.3, 0.7) s at t_step = 1 ms: steps 300..699 and 2000..3499 are lost.
  FaultSpec s;
  s.blackouts = {{2.0, 3.5}, {0.3, 0.7}};
  LinkFaults f(s, 1, command_stream(4), kStep);
  const auto d = decisions(f, 5000);
  EXPECT_FALSE(d[299]);  // just before t0
  EXPECT_TRUE(d[300]);   // at t0
  EXPECT_TRUE(d[699]);   // last step inside
  EXPECT_FALSE(d[700]);  // at t1
  EXPECT_FALSE(d[1999]);
  EXPECT_TRUE(d[2000]);
  EXPECT_TRUE(d[3499]);
  EXPECT_FALSE(d[3500]);
  EXPECT_EQ(count_true(d), 400 + 1500);
  EXPECT_EQ(f.counts().dropped_blackout, 1900u);
  EXPECT_EQ(f.counts().dropped(), 1900u);
}

TEST(LinkFaults, BlackoutBoundariesAreExactForEveryMillisecond) {
  // Given a 1-step window [k/1000, (k+1)/1000) for each k in 0..20000 (t0 written as the decimal
  // a config would give), Then step k alone is lost: t = k t_step never falls short of t0 by rounding.
  for (std::int64_t k = 1; k <= 20000; k += 7) {
    FaultSpec s;
    s.blackouts = {{static_cast<double>(k) / 1000.0, static_cast<double>(k + 1) / 1000.0}};
    LinkFaults f(s, 1, state_stream(1), kStep);
    ASSERT_FALSE(f.dropped(k - 1)) << k;
    ASSERT_TRUE(f.dropped(k)) << k;
    ASSERT_FALSE(f.dropped(k + 1)) << k;
  }
}

TEST(LinkFaults, BlackoutTakesPrecedenceOverRandomDrops) {
  // Given p = 0.5 and a blackout [1, 2) s, Then every step in the window is lost and counted as blackout.
  FaultSpec s = iid(0.5);
  s.blackouts = {{1.0, 2.0}};
  LinkFaults f(s, 9, edge_stream(4, 5), kStep);
  const auto d = decisions(f, 3000);
  for (std::int64_t k = 1000; k < 2000; ++k) ASSERT_TRUE(d[static_cast<size_t>(k)]) << k;
  EXPECT_EQ(f.counts().dropped_blackout, 1000u);
  // The other 2000 steps: Binomial(2000, 0.5), sd 22.4.
  EXPECT_NEAR(static_cast<double>(f.counts().dropped_iid), 1000.0, 5 * 22.4);
}

TEST(LinkFaults, RandomDropsDoNotDependOnOtherConfiguredCauses) {
  // Given the same i.i.d. link with and without a blackout, Then outside the window they decide alike.
  FaultSpec with = iid(0.2);
  with.blackouts = {{1.0, 2.0}};
  LinkFaults a(iid(0.2), 3, edge_stream(1, 2), kStep), b(with, 3, edge_stream(1, 2), kStep);
  const auto da = decisions(a, 3000), db = decisions(b, 3000);
  for (size_t k = 0; k < da.size(); ++k)
    if (k < 1000 || k >= 2000) {
      ASSERT_EQ(da[k], db[k]) << k;
    }
}

TEST(LinkFaults, GilbertElliottMeanLossIsTheStationaryBadProbability) {
  // Given p(good->bad) = 0.01 and p(bad->good) = 0.2, Then the long-run loss is 0.01 / 0.21 = 0.0476.
  // The chain has lag-one correlation 1 - 0.21 = 0.79, so over 2e5 steps the loss fraction has standard
  // deviation sqrt(pi_b pi_g (1.79 / 0.21) / n) = 1.4e-3; allow 5 sd.
  FaultSpec s;
  s.p_good_bad = 0.01;
  s.p_bad_good = 0.2;
  ASSERT_TRUE(s.burst());
  const std::int64_t n = 200000;
  LinkFaults f(s, 11, edge_stream(3, 4), kStep);
  const auto d = decisions(f, n);
  const double loss = static_cast<double>(count_true(d)) / static_cast<double>(n);
  EXPECT_NEAR(loss, 0.01 / 0.21, 5 * 1.4e-3);
  EXPECT_EQ(f.counts().dropped_burst, static_cast<std::uint64_t>(count_true(d)));
  EXPECT_EQ(f.counts().dropped_iid, 0u);
  // Bursts last 1 / p(bad->good) = 5 steps on average (about 1900 bursts: sd of the mean ~0.1).
  EXPECT_NEAR(mean_run_length(d), 5.0, 0.5);
}

TEST(LinkFaults, GilbertElliottBurstsAreLongerThanIidLossAtTheSameRate) {
  // Given an i.i.d. link with the same mean loss as the burst link, Then its losses come in runs of
  // about 1 / (1 - p) = 1.05 steps, against 5 for the burst link.
  const double p = 0.01 / 0.21;
  FaultSpec burst;
  burst.p_good_bad = 0.01;
  burst.p_bad_good = 0.2;
  LinkFaults b(burst, 11, edge_stream(3, 4), kStep), i(iid(p), 11, edge_stream(3, 4), kStep);
  const auto db = decisions(b, 200000), di = decisions(i, 200000);
  EXPECT_NEAR(static_cast<double>(count_true(di)), static_cast<double>(count_true(db)),
              0.15 * static_cast<double>(count_true(db)));
  EXPECT_LT(mean_run_length(di), 1.1);
  EXPECT_GT(mean_run_length(db), 3.0 * mean_run_length(di));
}

TEST(LinkFaults, DecisionsDoNotDependOnWhichStepsWereQueried) {
  // Given a burst link queried every step and the same link queried every 7th step (and once back
  // in time, which replays the chain), Then they agree wherever both were asked.
  FaultSpec s;
  s.drop = 0.05;
  s.p_good_bad = 0.02;
  s.p_bad_good = 0.3;
  LinkFaults every(s, 5, edge_stream(5, 6), kStep), sparse(s, 5, edge_stream(5, 6), kStep);
  const auto d = decisions(every, 5000);
  for (std::int64_t k = 0; k < 5000; k += 7) ASSERT_EQ(sparse.dropped(k), d[static_cast<size_t>(k)]) << k;
  for (std::int64_t k = 1000; k < 1100; ++k) ASSERT_EQ(sparse.dropped(k), d[static_cast<size_t>(k)]) << k;
  EXPECT_EQ(sparse.dropped(4998), d[4998]);  // the same step twice: the same answer
  EXPECT_EQ(sparse.dropped(4998), d[4998]);
}

TEST(LinkFaults, GoingBackInTimeReplaysTheBurstChain) {
  // Given a burst-only link (lost <=> bad), When it is asked for a step kq while good and then for an
  // earlier step kb whose predecessor was bad, Then it replays the chain and answers as in step order.
  FaultSpec s;
  s.p_good_bad = 0.02;
  s.p_bad_good = 0.3;
  LinkFaults every(s, 5, edge_stream(5, 6), kStep), back(s, 5, edge_stream(5, 6), kStep);
  const auto d = decisions(every, 5000);
  std::int64_t kb = 1001;
  while (kb < 4000 && !(d[static_cast<size_t>(kb - 1)] && d[static_cast<size_t>(kb)])) ++kb;
  std::int64_t kq = kb + 200;
  while (kq < 5000 && d[static_cast<size_t>(kq)]) ++kq;
  ASSERT_LT(kb, 4000);  // test setup: a burst of at least two steps exists
  ASSERT_LT(kq, 5000);
  EXPECT_FALSE(back.dropped(kq));
  for (std::int64_t k = kb; k < kb + 50; ++k) ASSERT_EQ(back.dropped(k), d[static_cast<size_t>(k)]) << k;
}

TEST(LinkFaults, IidLossIsIndependentOfTheBurstState) {
  // Given i.i.d. loss 0.1 on top of bursts (0.05 / 0.5), Then the i.i.d. cause drops 10 % of the steps
  // the chain leaves good: the two causes draw from independent streams.  About 1.8e5 good steps over
  // 2e5: sd of the rate 7e-4; allow 5 sd.
  FaultSpec s;
  s.drop = 0.1;
  s.p_good_bad = 0.05;
  s.p_bad_good = 0.5;
  LinkFaults f(s, 21, edge_stream(1, 2), kStep);
  decisions(f, 200000);
  const auto& c = f.counts();
  const double good_steps = static_cast<double>(c.decided - c.dropped_burst);
  EXPECT_NEAR(static_cast<double>(c.dropped_burst) / 200000.0, 0.05 / 0.55, 0.01);
  EXPECT_NEAR(static_cast<double>(c.dropped_iid) / good_steps, 0.1, 5 * 7e-4);
}

TEST(LinkFaults, CountsByCauseSumToTheDrops) {
  // Given every cause at once over 10 s, Then each cause fires and the causes add up to the losses.
  FaultSpec s;
  s.drop = 0.1;
  s.p_good_bad = 0.005;
  s.p_bad_good = 0.1;
  s.blackouts = {{1.0, 2.0}, {5.0, 5.5}};
  LinkFaults f(s, 13, command_stream(2), kStep);
  const auto d = decisions(f, 10000);
  const auto& c = f.counts();
  EXPECT_EQ(c.decided, 10000u);
  EXPECT_EQ(c.dropped_blackout, 1500u);
  EXPECT_GT(c.dropped_burst, 0u);
  EXPECT_GT(c.dropped_iid, 0u);
  EXPECT_EQ(c.dropped_iid + c.dropped_burst + c.dropped_blackout, c.dropped());
  EXPECT_EQ(c.dropped(), static_cast<std::uint64_t>(count_true(d)));
}

TEST(FaultsConfig, AnyIsTrueOnlyWithSomeActiveLink) {
  FaultsConfig f;
  EXPECT_FALSE(f.any());
  f.edges[{1, 2}] = FaultSpec{};
  EXPECT_FALSE(f.any());  // an entry with nothing set
  f.state_links[3].blackouts = {{1.0, 2.0}};
  EXPECT_TRUE(f.any());
  FaultsConfig g;
  g.command_links[1].drop = 0.1;
  EXPECT_TRUE(g.any());
  FaultsConfig h;
  h.edges[{1, 2}].delay_steps = 1;
  EXPECT_TRUE(h.any());
}

}  // namespace
}  // namespace hfc
