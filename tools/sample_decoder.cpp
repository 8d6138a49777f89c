#include "tools/sample_decoder.hpp"

namespace hfc::tools {
namespace {

template <size_t N>
Numbers numbers(const std::array<double, N>& a, std::vector<std::string> units = {}) {
  return Numbers{std::vector<double>(a.begin(), a.end()), std::move(units)};
}

Field f(const char* name, std::int64_t v) { return {name, v, ""}; }
Field u(const char* name, std::uint64_t v) { return {name, v, ""}; }
Field d(const char* name, double v, const char* unit = "") { return {name, v, unit}; }
Field b(const char* name, bool v) { return {name, v, ""}; }
template <size_t N>
Field a(const char* name, const std::array<double, N>& v, std::vector<std::string> units = {}) {
  return {name, numbers(v, std::move(units)), ""};
}
Field e(const char* name, const char* const* names, size_t count, std::uint32_t v) {
  if (v < count) return {name, EnumName{names[v]}, ""};
  return {name, EnumName{std::to_string(v)}, ""};
}

// Units of the 6-vectors x_i = [p (m), Euler angles (rad)] and their rates (idl/hfc.idl).
const std::vector<std::string> kPose{"m", "rad"};
const std::vector<std::string> kRate{"m/s", "rad/s"};
const std::vector<std::string> kAccel{"m/s^2", "rad/s^2"};

const char* const kUavMode[] = {"UAV_FLYING", "UAV_HELD", "UAV_FAILSAFE"};
const char* const kAgentPhase[] = {"AGENT_STARTING", "AGENT_READY", "AGENT_RUNNING", "AGENT_DONE", "AGENT_FAILED",
                                   "AGENT_DIVERGED"};
const char* const kEdgeState[] = {"EDGE_ALIVE", "EDGE_STALE", "EDGE_LOST"};
const char* const kPlantPhase[] = {"PLANT_WAITING", "PLANT_RUNNING", "PLANT_DONE", "PLANT_FAILED"};

template <typename T, size_t N>
Field enum_field(const char* name, const char* const (&names)[N], T v) {
  return e(name, names, N, static_cast<std::uint32_t>(v));
}

Record diagnostics(const msg::AgentDiagnostics& s) {
  return {f("step", s.step()),
          a("reference", s.reference(), {"m"}),
          d("thrust", s.thrust(), "N"),
          a("tau", s.tau(), {"N"}),
          a("motor_forces", s.motor_forces(), {"N"}),
          a("w_hat", s.w_hat(), kAccel),
          a("x_tilde", s.x_tilde(), kPose),
          a("s_tilde", s.s_tilde()),
          a("delta_x_bar", s.delta_x_bar(), {"m"}),
          a("s_bar", s.s_bar()),
          a("u_bar", s.u_bar(), {"m/s^2"}),
          a("delta_x_p", s.delta_x_p(), {"m"}),
          a("s_p", s.s_p()),
          a("attitude_ref", s.attitude_ref(), {"rad"}),
          a("zeta1", s.zeta1(), {"rad/s"}),
          a("zeta2", s.zeta2(), {"rad/s^2"}),
          a("delta_x_a", s.delta_x_a(), {"rad"}),
          a("s_a", s.s_a()),
          d("intro", s.intro()),
          u("flags", s.flags())};
}

Record truth(const msg::UavTruth& s) {
  return {u("uav_id", s.uav_id()),
          a("x", s.x(), kPose),
          a("v", s.v(), kRate),
          a("w", s.w(), kAccel),
          a("applied_motor_forces", s.applied_motor_forces(), {"N"}),
          enum_field("mode", kUavMode, s.mode()),
          b("agent_lost", s.agent_lost())};
}

Record edge(const msg::EdgeHealth& s) {
  return {u("from_uav", s.from_uav()),
          d("rate_hz", s.rate_hz(), "Hz"),
          d("age_s", s.age_s(), "s"),
          u("received", s.received()),
          u("drops", s.drops()),
          enum_field("state", kEdgeState, s.state()),
          u("injected_iid", s.injected_iid()),
          u("injected_burst", s.injected_burst()),
          u("injected_blackout", s.injected_blackout()),
          u("stale_steps", s.stale_steps()),
          u("timeouts", s.timeouts())};
}

Record command_link(const msg::CommandLinkCounts& s) {
  return {u("uav_id", s.uav_id()),
          u("injected_iid", s.injected_iid()),
          u("injected_burst", s.injected_burst()),
          u("injected_blackout", s.injected_blackout()),
          u("held", s.held()),
          u("failsafe", s.failsafe()),
          b("lost", s.lost())};
}

template <typename T, typename F>
Records records(const std::vector<T>& items, F&& one) {
  Records r;
  r.items.reserve(items.size());
  for (const T& x : items) r.items.push_back(one(x));
  return r;
}

}  // namespace

Record decode(const msg::UavState& s) {
  return {u("uav_id", s.uav_id()),      f("step", s.step()),
          d("t", s.t(), "s"),           a("x", s.x(), kPose),
          a("v", s.v(), kRate),         b("final_step", s.final_step()),
          b("command_applied", s.command_applied()), b("agent_lost", s.agent_lost())};
}

Record decode(const msg::MotorCommand& s) {
  return {u("uav_id", s.uav_id()), f("step", s.step()), a("motor_forces", s.motor_forces(), {"N"})};
}

Record decode(const msg::VirtualError& s) {
  return {u("uav_id", s.uav_id()),
          f("step", s.step()),
          a("delta_x_bar", s.delta_x_bar(), {"m"}),
          a("delta_v_bar", s.delta_v_bar(), {"m/s"}),
          b("has_previous", s.has_previous()),
          a("previous_delta_x_bar", s.previous_delta_x_bar(), {"m"}),
          a("previous_delta_v_bar", s.previous_delta_v_bar(), {"m/s"})};
}

Record decode(const msg::AgentDiagnosticsBatch& s) {
  return {u("uav_id", s.uav_id()), {"steps", records(s.steps(), diagnostics), ""}};
}

Record decode(const msg::PlantTelemetryBatch& s) {
  Records steps = records(s.steps(), [](const msg::PlantTelemetry& t) {
    return Record{f("step", t.step()), d("t", t.t(), "s"), {"uavs", records(t.uavs(), truth), ""}};
  });
  return {{"steps", std::move(steps), ""},
          u("held_commands", s.held_commands()),
          u("deadline_misses", s.deadline_misses()),
          d("step_rate", s.step_rate(), "steps/s")};
}

Record decode(const msg::AgentStatus& s) {
  const auto& l = s.state_link();
  return {u("uav_id", s.uav_id()),
          enum_field("phase", kAgentPhase, s.phase()),
          f("next_step", s.next_step()),
          f("start_step", s.start_step()),
          u("steps", s.steps()),
          u("invalid_inputs", s.invalid_inputs()),
          f("pid", s.pid()),
          {"edges", records(s.edges(), edge), ""},
          {"state_link",
           Nested{{u("injected_iid", l.injected_iid()), u("injected_burst", l.injected_burst()),
                   u("injected_blackout", l.injected_blackout()), u("predicted_steps", l.predicted_steps()),
                   u("resyncs", l.resyncs())}},
           ""}};
}

Record decode(const msg::PlantStatus& s) {
  const auto& r = s.rejected();
  return {enum_field("phase", kPlantPhase, s.phase()),
          f("step", s.step()),
          f("total_steps", s.total_steps()),
          b("realtime", s.realtime()),
          d("rate_factor", s.rate_factor()),
          {"message", s.message().to_string(), ""},
          {"commands", records(s.commands(), command_link), ""},
          {"rejected", Counts{std::vector<std::uint64_t>(r.begin(), r.end())}, ""}};
}

std::optional<std::int64_t> step_of(const msg::UavState& s) { return s.step(); }
std::optional<std::int64_t> step_of(const msg::MotorCommand& s) { return s.step(); }
std::optional<std::int64_t> step_of(const msg::VirtualError& s) { return s.step(); }
std::optional<std::int64_t> step_of(const msg::AgentDiagnosticsBatch&) { return std::nullopt; }
std::optional<std::int64_t> step_of(const msg::PlantTelemetryBatch& s) {
  if (s.steps().empty()) return std::nullopt;
  return s.steps().back().step();
}
std::optional<std::int64_t> step_of(const msg::AgentStatus&) { return std::nullopt; }
std::optional<std::int64_t> step_of(const msg::PlantStatus&) { return std::nullopt; }

Record decode(const msg::UavStateBatch& s) {
  return {{"states", records(s.states(), [](const msg::UavState& x) { return decode(x); }), ""}};
}

Record decode(const msg::MotorCommandBatch& s) {
  return {{"commands", records(s.commands(), [](const msg::MotorCommand& x) { return decode(x); }), ""}};
}

std::optional<std::int64_t> step_of(const msg::UavStateBatch& s) {
  std::optional<std::int64_t> newest;
  for (const msg::UavState& x : s.states())
    if (!newest || x.step() > *newest) newest = x.step();
  return newest;
}
std::optional<std::int64_t> step_of(const msg::MotorCommandBatch&) { return std::nullopt; }

}  // namespace hfc::tools
