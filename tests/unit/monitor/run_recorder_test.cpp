#include "monitor/run_recorder.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hfc::monitor {
namespace {

TEST(RunRecorder, WritesDecimatedRowsAndASummaryWithEveryKey) {
  const auto dir = std::filesystem::temp_directory_path() / "hfc_recorder_test";
  std::filesystem::remove_all(dir);
  {
    RunRecorder rec(dir, {"unit", "x.yaml", "tsc", "test", 0.001, 0.01, 2}, {0.001, 10, 0.005, 4.0}, 5);
    std::vector<UavRecord> r(2);
    for (std::int64_t k = 0; k < 10; ++k) {
      r[0].thrust = 20.0 + 0.1 * static_cast<double>(k);
      r[1].state.x(0) = 1.0 / 3.0;
      rec.record(k, static_cast<double>(k) * 0.001, r);
    }
    rec.finish(0.5, false, "");
  }
  std::ifstream csv(dir / "timeseries.csv");
  std::string header, row0, row1, extra;
  std::getline(csv, header);
  std::getline(csv, row0);
  std::getline(csv, row1);
  EXPECT_FALSE(std::getline(csv, extra));  // rows at k = 0 and k = 5 only
  const auto cols = RunRecorder::columns(2);
  EXPECT_EQ(cols.size(), 1u + 2u * 34u + 10u);
  EXPECT_EQ(std::count(header.begin(), header.end(), ',') + 1, static_cast<long>(cols.size()));
  EXPECT_EQ(std::count(row1.begin(), row1.end(), ','), std::count(header.begin(), header.end(), ','));
  EXPECT_THAT(header, testing::StartsWith("t,uav1_x,uav1_y,uav1_z"));
  EXPECT_THAT(row1, testing::StartsWith("0.005,"));
  EXPECT_THAT(row1, testing::HasSubstr(",20.5,"));                // uav1_thrust at k = 5, exact
  EXPECT_THAT(row1, testing::HasSubstr(",0.3333333333333333,"));  // shortest round trip

  std::ifstream js(dir / "summary.json");
  std::stringstream s;
  s << js.rdbuf();
  for (const char* key :
       {"\"schema\": 1", "\"max_roll_deg\"", "\"max_pitch_deg\"", "\"bounds\"", "\"delta_x_bar\"", "\"formation_error\"",
        "\"settle_time_s\"", "\"0.1\"", "\"0.01\"", "\"tv_tau_0_4s\"", "\"tv_thrust_0_4s\"", "\"tv_tau_last_window\"",
        "\"tv_thrust_last_window\"", "\"motor_force_min\"", "\"motor_force_max\"", "\"diverged\": false",
        "\"wall_time_s\": 0.5", "\"steps\": 10"})
    EXPECT_THAT(s.str(), testing::HasSubstr(key));
  std::filesystem::remove_all(dir);
}

TEST(RunRecorder, NamesTheDirectoryItCannotCreate) {
  try {
    RunRecorder rec("/proc/hfc_cannot_create_this", {"u", "x", "tsc", "t", 0.001, 1.0, 1}, {0.001, 10, 1.0, 4.0}, 1);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("/proc/hfc_cannot_create_this"));
  }
}

}  // namespace
}  // namespace hfc::monitor
