#include "tools/sample_decoder.hpp"

#include <gtest/gtest.h>

namespace hfc::tools {
namespace {

TEST(SampleDecoder, DecodesAUavStateWithTheIdlNamesAndUnits) {
  msg::UavState s;
  s.uav_id(3);
  s.step(120);
  s.t(0.12);
  s.x({3.9, 1.1, 0.07, 0.001, -0.002, 0.0});
  s.v({0.5, 0, 0, 0, 0, 0.25});
  s.command_applied(true);
  EXPECT_EQ(to_text(decode(s)),
            "uav_id=3 step=120 t=0.12 s x=[3.9, 1.1, 0.07 m; 0.001, -0.002, 0 rad] "
            "v=[0.5, 0, 0 m/s; 0, 0, 0.25 rad/s] final_step=false command_applied=true agent_lost=false");
  EXPECT_EQ(step_of(s), 120);
}

TEST(SampleDecoder, DecodesAPlantStatusWithEnumNamesSequencesAndItsMessage) {
  msg::PlantStatus s;
  s.phase(msg::PLANT_WAITING);
  s.step(0);
  s.total_steps(5000);
  s.rate_factor(1.0);
  s.message("not ready: UAV 6 (no agent)");
  msg::CommandLinkCounts c;
  c.uav_id(6);
  c.lost(true);
  s.commands().push_back(c);
  s.rejected()[2] = 4;
  EXPECT_EQ(to_json(decode(s)),
            R"j({"phase":"PLANT_WAITING","step":0,"total_steps":5000,"realtime":false,"rate_factor":1.0,)j"
            R"j("message":"not ready: UAV 6 (no agent)","commands":[{"uav_id":6,"injected_iid":0,"injected_burst":0,)j"
            R"j("injected_blackout":0,"held":0,"failsafe":0,"lost":true}],"rejected":[0,0,4,0,0,0,0]})j");
  EXPECT_FALSE(step_of(s));
}

TEST(SampleDecoder, NamesAnEnumValueOutsideTheIdlByItsNumber) {
  // Given a hostile writer's phase 99, when decoded, then it is shown as 99, not read out of bounds.
  msg::PlantStatus s;
  s.phase(static_cast<msg::PlantPhase>(99));
  EXPECT_EQ(to_text(decode(s)).rfind("phase=99 ", 0), 0u);
}

TEST(SampleDecoder, DecodesTelemetryBatchesStepByStepAndUavByUav) {
  msg::PlantTelemetryBatch b;
  for (int k = 7; k <= 8; ++k) {
    msg::PlantTelemetry t;
    t.step(k);
    t.t(k * 0.001);
    msg::UavTruth u;
    u.uav_id(1);
    u.mode(msg::UAV_HELD);
    t.uavs().push_back(u);
    b.steps().push_back(t);
  }
  b.step_rate(812.5);
  const std::string text = to_text(decode(b));
  EXPECT_EQ(text.rfind("steps=[{step=7 t=0.007 s uavs=[{uav_id=1 x=[0, 0, 0 m; 0, 0, 0 rad]", 0), 0u) << text;
  EXPECT_NE(text.find("mode=UAV_HELD"), std::string::npos);
  EXPECT_NE(text.find("step_rate=812.5 steps/s"), std::string::npos);
  EXPECT_EQ(step_of(b), 8);
  EXPECT_FALSE(step_of(msg::PlantTelemetryBatch{}));
}

TEST(SampleDecoder, DecodesEveryOtherType) {
  msg::MotorCommand c;
  c.uav_id(2);
  c.motor_forces({5.1, 5.2, 5.3, 5.4});
  EXPECT_EQ(to_text(decode(c)), "uav_id=2 step=0 motor_forces=[5.1, 5.2, 5.3, 5.4 N]");
  msg::VirtualError e;
  e.delta_x_bar({0.1, 0, 0});
  EXPECT_NE(to_text(decode(e)).find("delta_x_bar=[0.1, 0, 0 m] delta_v_bar=[0, 0, 0 m/s] has_previous=false"),
            std::string::npos);
  msg::AgentDiagnosticsBatch d;
  d.uav_id(4);
  d.steps().resize(1);
  d.steps()[0].thrust(20.4);
  EXPECT_NE(to_text(decode(d)).find("thrust=20.4 N"), std::string::npos);
  EXPECT_FALSE(step_of(d));  // six writers: no single sequence
  msg::AgentStatus a;
  a.phase(msg::AGENT_RUNNING);
  a.edges().resize(1);
  a.edges()[0].rate_hz(990);
  const std::string as = to_text(decode(a));
  EXPECT_NE(as.find("phase=AGENT_RUNNING"), std::string::npos) << as;
  EXPECT_NE(as.find("rate_hz=990 Hz"), std::string::npos) << as;
  EXPECT_NE(as.find("state=EDGE_ALIVE"), std::string::npos) << as;
  EXPECT_NE(as.find("state_link={injected_iid=0"), std::string::npos) << as;
}

TEST(SampleDecoder, DecodesBatchesEntryByEntryAsTheirOwnTypes) {
  msg::UavStateBatch s;
  s.states().resize(2);
  s.states()[0].uav_id(3);
  s.states()[0].step(41);
  s.states()[1].uav_id(4);
  s.states()[1].step(40);  // a repair of an older step in the same batch
  const std::string st = to_text(decode(s));
  EXPECT_EQ(st.rfind("states=[{uav_id=3 step=41 t=0 s x=[0, 0, 0 m; 0, 0, 0 rad]", 0), 0u) << st;
  EXPECT_NE(st.find("{uav_id=4 step=40"), std::string::npos) << st;
  EXPECT_EQ(step_of(s), 41);  // the newest
  EXPECT_FALSE(step_of(msg::UavStateBatch{}));
  msg::MotorCommandBatch c;
  c.commands().resize(1);
  c.commands()[0].uav_id(7);
  c.commands()[0].motor_forces({5.1, 5.2, 5.3, 5.4});
  EXPECT_EQ(to_text(decode(c)), "commands=[{uav_id=7 step=0 motor_forces=[5.1, 5.2, 5.3, 5.4 N]}]");
  EXPECT_FALSE(step_of(c));  // a writer per agent process: no single sequence
}

}  // namespace
}  // namespace hfc::tools
