#include "agents/agent_messages.hpp"

#include "common/dds/eigen_array.hpp"
#include "common/dds/protocol_enums.hpp"

namespace hfc::agents {

msg::AgentDiagnostics diagnostics_msg(std::int64_t k, const UavController::Output& out) {
  const UavController::Diagnostics& d = out.diag;
  msg::AgentDiagnostics m;
  m.step(k);
  dds::put<3>(m.reference(), d.reference);
  m.thrust(out.thrust);
  dds::put<3>(m.tau(), out.tau);
  dds::put<4>(m.motor_forces(), out.motor_forces);
  dds::put<6>(m.w_hat(), d.w_hat);
  dds::put<6>(m.x_tilde(), d.x_tilde);
  dds::put<6>(m.s_tilde(), d.s_tilde);
  dds::put<3>(m.delta_x_bar(), d.virtual_error.delta_x_bar);
  dds::put<3>(m.s_bar(), d.s_bar);
  dds::put<3>(m.u_bar(), d.u_bar);
  dds::put<3>(m.delta_x_p(), d.delta_x_p);
  dds::put<3>(m.s_p(), d.s_p);
  dds::put<3>(m.attitude_ref(), d.attitude_ref);
  dds::put<3>(m.zeta1(), d.zeta1);
  dds::put<3>(m.zeta2(), d.zeta2);
  dds::put<3>(m.delta_x_a(), d.delta_x_a);
  dds::put<3>(m.s_a(), d.s_a_hat);
  m.intro(d.intro);
  m.flags(d.flags());
  return m;
}

void put_error(const ErrorSample& e, msg::VirtualError& m) {
  m.uav_id(static_cast<uint16_t>(e.uav_id));
  m.step(e.step);
  dds::put<3>(m.delta_x_bar(), e.error.delta_x_bar);
  dds::put<3>(m.delta_v_bar(), e.error.delta_v_bar);
  m.has_previous(e.previous.has_value());
  if (e.previous) {
    dds::put<3>(m.previous_delta_x_bar(), e.previous->delta_x_bar);
    dds::put<3>(m.previous_delta_v_bar(), e.previous->delta_v_bar);
  }
}

ErrorSample error_from_msg(const msg::VirtualError& m) {
  ErrorSample e;
  e.uav_id = m.uav_id();
  e.step = m.step();
  e.error = {dds::get<3>(m.delta_x_bar()), dds::get<3>(m.delta_v_bar())};
  if (m.has_previous())
    e.previous = VirtualError{dds::get<3>(m.previous_delta_x_bar()), dds::get<3>(m.previous_delta_v_bar())};
  return e;
}

StateSample state_from_msg(const msg::UavState& m) {
  StateSample st;
  st.uav_id = m.uav_id();
  st.step = m.step();
  st.t = m.t();
  st.state.x = dds::get<6>(m.x());
  st.state.v = dds::get<6>(m.v());
  st.final_step = m.final_step();
  st.command_applied = m.command_applied();
  st.agent_lost = m.agent_lost();
  return st;
}

msg::EdgeState to_msg(EdgeHealthState s) {
  return s == EdgeHealthState::kAlive ? msg::EdgeState::EDGE_ALIVE
         : s == EdgeHealthState::kStale ? msg::EdgeState::EDGE_STALE
                                        : msg::EdgeState::EDGE_LOST;
}

msg::AgentStatus status_msg(const AgentReport& r, int uav_id, std::int64_t pid) {
  msg::AgentStatus st;
  for (const AgentReport::Edge& e : r.edges) {
    msg::EdgeHealth h;
    h.from_uav(static_cast<uint16_t>(e.from_uav));
    h.rate_hz(e.rate_hz);
    h.age_s(e.age_s);
    h.received(e.received);
    h.drops(e.drops);
    h.state(to_msg(e.state));
    h.injected_iid(e.injected.injected.dropped_iid);
    h.injected_burst(e.injected.injected.dropped_burst);
    h.injected_blackout(e.injected.injected.dropped_blackout);
    h.stale_steps(e.injected.stale_steps);
    h.timeouts(e.timeouts);
    st.edges().push_back(h);
  }
  st.state_link().injected_iid(r.state_link.state_injected.dropped_iid);
  st.state_link().injected_burst(r.state_link.state_injected.dropped_burst);
  st.state_link().injected_blackout(r.state_link.state_injected.dropped_blackout);
  st.state_link().predicted_steps(r.state_link.predicted_steps);
  st.state_link().resyncs(r.state_link.resyncs);
  st.uav_id(static_cast<uint16_t>(uav_id));
  st.phase(dds::to_msg(r.phase));
  st.next_step(r.next_step);
  st.start_step(r.start_step);
  st.steps(r.steps);
  st.invalid_inputs(r.invalid_inputs);
  st.pid(pid);
  return st;
}

}  // namespace hfc::agents
