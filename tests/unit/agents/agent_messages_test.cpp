// Every field of the agent's samples lands in its own IDL field, and back: each input field gets a value
// no other field has, so a swapped or forgotten field fails.
#include "agents/agent_messages.hpp"

#include <gtest/gtest.h>

#include <array>

namespace hfc::agents {
namespace {

/// base, base + 1, ... (every vector its own range of values).
template <int N>
Eigen::Matrix<double, N, 1> seq(double base) {
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v(i) = base + i;
  return v;
}

template <size_t N>
void expect_seq(const std::array<double, N>& a, double base, const char* field) {
  for (size_t i = 0; i < N; ++i) EXPECT_EQ(a[i], base + static_cast<double>(i)) << field << "[" << i << "]";
}

TEST(AgentMessages, DiagnosticsCarryEveryFieldInItsPlace) {
  UavController::Output out;
  out.thrust = 21.5;
  out.tau = seq<3>(10);
  out.motor_forces = seq<4>(20);
  UavController::Diagnostics& d = out.diag;
  d.reference = seq<3>(30);
  d.w_hat = seq<6>(40);
  d.x_tilde = seq<6>(50);
  d.s_tilde = seq<6>(60);
  d.virtual_error.delta_x_bar = seq<3>(70);
  d.virtual_error.delta_v_bar = seq<3>(75);  // not recorded: the monitor's delta_x_bar is enough
  d.s_bar = seq<3>(80);
  d.u_bar = seq<3>(90);
  d.delta_x_p = seq<3>(100);
  d.s_p = seq<3>(110);
  d.attitude_ref = seq<3>(120);
  d.zeta1 = seq<3>(130);
  d.zeta2 = seq<3>(140);
  d.delta_x_a = seq<3>(150);
  d.s_a_hat = seq<3>(160);
  d.intro = 0.25;
  d.zeta2_saturated = true;
  d.motor_clipped = true;
  const msg::AgentDiagnostics m = diagnostics_msg(4711, out);
  EXPECT_EQ(m.step(), 4711);
  EXPECT_EQ(m.thrust(), 21.5);
  expect_seq(m.tau(), 10, "tau");
  expect_seq(m.motor_forces(), 20, "motor_forces");
  expect_seq(m.reference(), 30, "reference");
  expect_seq(m.w_hat(), 40, "w_hat");
  expect_seq(m.x_tilde(), 50, "x_tilde");
  expect_seq(m.s_tilde(), 60, "s_tilde");
  expect_seq(m.delta_x_bar(), 70, "delta_x_bar");
  expect_seq(m.s_bar(), 80, "s_bar");
  expect_seq(m.u_bar(), 90, "u_bar");
  expect_seq(m.delta_x_p(), 100, "delta_x_p");
  expect_seq(m.s_p(), 110, "s_p");
  expect_seq(m.attitude_ref(), 120, "attitude_ref");
  expect_seq(m.zeta1(), 130, "zeta1");
  expect_seq(m.zeta2(), 140, "zeta2");
  expect_seq(m.delta_x_a(), 150, "delta_x_a");
  expect_seq(m.s_a(), 160, "s_a");
  EXPECT_EQ(m.intro(), 0.25);
  EXPECT_EQ(m.flags(), 4 | 32);  // bit 2 zeta_2 clipped, bit 5 a motor force clipped
}

TEST(AgentMessages, ErrorRoundTripsWithAndWithoutThePreviousStep) {
  ErrorSample e;
  e.uav_id = 5;
  e.step = 123456789012;
  e.error = {seq<3>(1), seq<3>(4)};
  msg::VirtualError m;
  put_error(e, m);
  EXPECT_EQ(m.uav_id(), 5);
  EXPECT_FALSE(m.has_previous());
  ErrorSample back = error_from_msg(m);
  EXPECT_EQ(back.uav_id, 5);
  EXPECT_EQ(back.step, 123456789012);
  EXPECT_EQ(back.error.delta_x_bar, seq<3>(1));
  EXPECT_EQ(back.error.delta_v_bar, seq<3>(4));
  EXPECT_FALSE(back.previous);

  e.previous = VirtualError{seq<3>(7), seq<3>(10)};
  put_error(e, m);  // the same sample rewritten, as the node does
  back = error_from_msg(m);
  ASSERT_TRUE(back.previous);
  EXPECT_EQ(back.previous->delta_x_bar, seq<3>(7));
  EXPECT_EQ(back.previous->delta_v_bar, seq<3>(10));
  EXPECT_EQ(back.error.delta_x_bar, seq<3>(1));

  e.previous.reset();
  put_error(e, m);  // a later sample without one must not carry the old previous error
  EXPECT_FALSE(error_from_msg(m).previous);
}

TEST(AgentMessages, StateFromTheWire) {
  msg::UavState m;
  m.uav_id(3);
  m.step(99);
  m.t(0.099);
  for (size_t i = 0; i < 6; ++i) {
    m.x()[i] = 1.0 + static_cast<double>(i);
    m.v()[i] = 11.0 + static_cast<double>(i);
  }
  m.final_step(true);
  m.command_applied(false);
  m.agent_lost(true);
  const StateSample s = state_from_msg(m);
  EXPECT_EQ(s.uav_id, 3);
  EXPECT_EQ(s.step, 99);
  EXPECT_EQ(s.t, 0.099);
  EXPECT_EQ(s.state.x, seq<6>(1));
  EXPECT_EQ(s.state.v, seq<6>(11));
  EXPECT_TRUE(s.final_step);
  EXPECT_FALSE(s.command_applied);
  EXPECT_TRUE(s.agent_lost);
}

TEST(AgentMessages, StatusCarriesEveryEdgeAndCounter) {
  AgentReport r;
  r.phase = AgentPhase::kRunning;
  r.next_step = 1001;
  r.start_step = 17;
  r.steps = 984;
  r.invalid_inputs = 3;
  r.state_link.state_injected.dropped_iid = 21;
  r.state_link.state_injected.dropped_burst = 22;
  r.state_link.state_injected.dropped_blackout = 23;
  r.state_link.predicted_steps = 24;
  r.state_link.resyncs = 25;
  for (int j = 0; j < 2; ++j) {
    AgentReport::Edge e;
    const auto b = static_cast<std::uint64_t>(100 * (j + 1));
    e.from_uav = 4 + j;
    e.rate_hz = 999.5 + j;
    e.age_s = 0.003 + j;
    e.received = b + 1;
    e.drops = b + 2;
    e.state = j == 0 ? EdgeHealthState::kStale : EdgeHealthState::kLost;
    e.injected.injected.dropped_iid = b + 3;
    e.injected.injected.dropped_burst = b + 4;
    e.injected.injected.dropped_blackout = b + 5;
    e.injected.stale_steps = b + 6;
    e.timeouts = b + 7;
    r.edges.push_back(e);
  }
  const msg::AgentStatus st = status_msg(r, 3, 4242);
  EXPECT_EQ(st.uav_id(), 3);
  EXPECT_EQ(st.pid(), 4242);
  EXPECT_EQ(st.phase(), msg::AgentPhase::AGENT_RUNNING);
  EXPECT_EQ(st.next_step(), 1001);
  EXPECT_EQ(st.start_step(), 17);
  EXPECT_EQ(st.steps(), 984u);
  EXPECT_EQ(st.invalid_inputs(), 3u);
  EXPECT_EQ(st.state_link().injected_iid(), 21u);
  EXPECT_EQ(st.state_link().injected_burst(), 22u);
  EXPECT_EQ(st.state_link().injected_blackout(), 23u);
  EXPECT_EQ(st.state_link().predicted_steps(), 24u);
  EXPECT_EQ(st.state_link().resyncs(), 25u);
  ASSERT_EQ(st.edges().size(), 2u);
  for (size_t j = 0; j < 2; ++j) {
    const msg::EdgeHealth& h = st.edges()[j];
    const auto b = static_cast<std::uint64_t>(100 * (j + 1));
    EXPECT_EQ(h.from_uav(), 4 + j);
    EXPECT_EQ(h.rate_hz(), 999.5 + static_cast<double>(j));
    EXPECT_EQ(h.age_s(), 0.003 + static_cast<double>(j));
    EXPECT_EQ(h.received(), b + 1);
    EXPECT_EQ(h.drops(), b + 2);
    EXPECT_EQ(h.injected_iid(), b + 3);
    EXPECT_EQ(h.injected_burst(), b + 4);
    EXPECT_EQ(h.injected_blackout(), b + 5);
    EXPECT_EQ(h.stale_steps(), b + 6);
    EXPECT_EQ(h.timeouts(), b + 7);
  }
  EXPECT_EQ(st.edges()[0].state(), msg::EdgeState::EDGE_STALE);
  EXPECT_EQ(st.edges()[1].state(), msg::EdgeState::EDGE_LOST);
  EXPECT_EQ(to_msg(EdgeHealthState::kAlive), msg::EdgeState::EDGE_ALIVE);
}

}  // namespace
}  // namespace hfc::agents
