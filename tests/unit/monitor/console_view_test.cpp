#include "monitor/console_view.hpp"

#include <cstdio>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hfc::monitor {
namespace {

TEST(LogChart, FillsColumnsByDecadeFromTheBottom) {
  // Axis 1e-4 .. 1e0 over 4 rows: one row per decade.  1e0 fills all 4, 1e-2 two, 1e-4 (the floor) one.
  const auto rows = log_chart({1.0, 1e-2, 1e-4}, 3, 4, 1e-4, 1.0);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0], "#  ");
  EXPECT_EQ(rows[1], "#  ");
  EXPECT_EQ(rows[2], "## ");
  EXPECT_EQ(rows[3], "###");
}

TEST(LogChart, KeepsTheNewestSamplesAtTheRightAndTheWorstPerColumn) {
  // Six samples into three columns: each column shows the larger of its two samples.
  const auto rows = log_chart({1e-4, 1.0, 1e-4, 1e-4, 1e-2, 1e-4}, 3, 4, 1e-4, 1.0);
  EXPECT_EQ(rows[0], "#  ");
  EXPECT_EQ(rows[3], "###");
  EXPECT_EQ(rows[2], "# #");
}

TEST(LineView, PrintsOnePlainLineWithTheWorstUavAndEdgeStates) {
  ConsoleSnapshot s;
  s.t = 12.5;
  s.duration = 120;
  s.step_rate = 800;
  s.realtime_factor = 0.8;
  s.formation_error = 3.2e-3;
  s.uavs = {{1, 1e-3, 0, 0, 0, 0, 20, UavStatus::kFlying}, {2, 5e-3, 0, 0, 0, 0, 20, UavStatus::kHeld}};
  s.edges = {{1, 2, 800, 0.001, 0, EdgeState::kAlive}, {2, 1, 0, 3.0, 5, EdgeState::kLost}};
  char buf[512] = {};
  std::FILE* f = fmemopen(buf, sizeof buf, "w");
  LineView(f).draw(s);
  std::fclose(f);
  const std::string line(buf);
  EXPECT_THAT(line, testing::HasSubstr("t   12.50 / 120 s"));
  EXPECT_THAT(line, testing::HasSubstr("worst UAV 2 (5.00e-03 m)"));
  EXPECT_THAT(line, testing::HasSubstr("edges: 0 stale, 1 lost"));
  EXPECT_EQ(std::count(line.begin(), line.end(), '\n'), 1);
}

}  // namespace
}  // namespace hfc::monitor

namespace hfc::monitor {
namespace {

TEST(WorstRows, AllInTheirOrderWhenTheyFit) {
  EXPECT_EQ(worst_rows({0.3, 0.1, 0.2}, 3), (std::vector<size_t>{0, 1, 2}));
  EXPECT_EQ(worst_rows({0.3, 0.1, 0.2}, 10), (std::vector<size_t>{0, 1, 2}));
  EXPECT_TRUE(worst_rows({0.3}, 0).empty());
}

TEST(WorstRows, RowsNotShownAreTheRestInIndexOrder) {
  EXPECT_EQ(rows_not_shown(5, {3, 0}), (std::vector<size_t>{1, 2, 4}));
  EXPECT_TRUE(rows_not_shown(3, {2, 1, 0}).empty());
  EXPECT_EQ(rows_not_shown(3, {}), (std::vector<size_t>{0, 1, 2}));
  // With worst_rows: what is shown and what is aggregated make up every row exactly once.
  const std::vector<double> bad{0.1, 0.9, 0.5, 0.7, 0.2, 0.3};
  const auto shown = worst_rows(bad, 3);
  const auto rest = rows_not_shown(bad.size(), shown);
  EXPECT_EQ(shown.size() + rest.size(), bad.size());
  EXPECT_EQ(rest, (std::vector<size_t>{0, 2, 4, 5}));
}

TEST(WorstRows, TheWorstFirstAndOneRowLeftForTheRestWhenTheyDoNot) {
  // Given 6 items and 4 rows: the 3 worst, worst first, ties to the lower index; row 4 is the aggregate's
  EXPECT_EQ(worst_rows({0.1, 0.5, 0.2, 0.5, 0.05, 0.3}, 4), (std::vector<size_t>{1, 3, 5}));
  // And one row: only the aggregate
  EXPECT_TRUE(worst_rows({0.1, 0.5}, 1).empty());
}

TEST(WorstRows, AHeldUavOutranksAnyErrorAndALostEdgeAnyAge) {
  ConsoleSnapshot::Uav far, held;
  far.pos_err = 1e3;
  held.pos_err = 1e-4;
  held.status = UavStatus::kHeld;
  EXPECT_GT(uav_badness(held), uav_badness(far));
  ConsoleSnapshot::Uav failsafe = held;
  failsafe.status = UavStatus::kFailsafe;
  EXPECT_GT(uav_badness(failsafe), uav_badness(held));
  ConsoleSnapshot::Edge old_alive, stale, lost;
  old_alive.state = EdgeState::kAlive;
  old_alive.age_s = 1e3;
  stale.state = EdgeState::kStale;
  stale.age_s = 0.2;
  lost.state = EdgeState::kLost;
  EXPECT_GT(edge_badness(stale), edge_badness(old_alive));
  EXPECT_GT(edge_badness(lost), edge_badness(stale));
  // So 100 UAVs in 5 rows show the held one and the 3 farthest
  std::vector<double> bad;
  for (int i = 0; i < 100; ++i) {
    ConsoleSnapshot::Uav u;
    u.pos_err = 1e-3 * i;
    u.status = i == 7 ? UavStatus::kHeld : UavStatus::kFlying;
    bad.push_back(uav_badness(u));
  }
  EXPECT_EQ(worst_rows(bad, 5), (std::vector<size_t>{7, 99, 98, 97}));
}

}  // namespace
}  // namespace hfc::monitor
