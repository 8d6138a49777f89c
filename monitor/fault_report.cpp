#include "monitor/fault_report.hpp"

namespace hfc::monitor {
namespace {

using Json = nlohmann::ordered_json;

Json link(const FaultReport::Link& l) {
  return {{"dropped_iid", l.dropped_iid}, {"dropped_burst", l.dropped_burst}, {"dropped_blackout", l.dropped_blackout}};
}

}  // namespace

FaultReport FaultReport::for_graph(std::uint64_t seed, const FormationGraph& graph) {
  FaultReport rep;
  rep.seed = seed;
  for (int i = 0; i < graph.size(); ++i) {
    for (const InNeighbour& nb : graph.in_neighbours(i)) rep.edges[{nb.index + 1, i + 1}] = {};
    rep.command[i + 1] = {};
    rep.state[i + 1] = {};
  }
  const std::uint64_t none[kCommandRejectReasons] = {};
  rep.set_rejected(none);
  return rep;
}

void FaultReport::add_agent(int uav, const std::vector<std::pair<int, Edge>>& in_edges, const State& s) {
  auto add = [](Link& to, const Link& l) {
    to.dropped_iid += l.dropped_iid;
    to.dropped_burst += l.dropped_burst;
    to.dropped_blackout += l.dropped_blackout;
  };
  for (const auto& [from, e] : in_edges) {
    Edge& to = edges[{from, uav}];
    add(to, e);
    to.stale_steps += e.stale_steps;
  }
  State& to = state[uav];
  add(to, s);
  to.predicted_steps += s.predicted_steps;
  to.resyncs += s.resyncs;
}

void FaultReport::set_rejected(const std::uint64_t (&by_reason)[kCommandRejectReasons]) {
  for (int r = 1; r < kCommandRejectReasons; ++r) rejected[reject_name(static_cast<CommandReject>(r))] = by_reason[r];
}

Json FaultReport::to_json() const {
  Json j;
  j["seed"] = seed;
  Json& e = j["edges"] = Json::object();
  for (const auto& [edge, v] : edges) {
    Json x = link(v);
    x["stale_steps"] = v.stale_steps;
    e[std::to_string(edge.first) + "->" + std::to_string(edge.second)] = x;
  }
  Json& c = j["command"] = Json::object();
  for (const auto& [id, v] : command) {
    Json x = link(v);
    x["held"] = v.held;
    x["failsafe"] = v.failsafe;
    c[std::to_string(id)] = x;
  }
  Json& st = j["state"] = Json::object();
  for (const auto& [id, v] : state) {
    Json x = link(v);
    x["predicted_steps"] = v.predicted_steps;
    x["resyncs"] = v.resyncs;
    st[std::to_string(id)] = x;
  }
  Json& r = j["rejected"] = Json::object();
  for (const auto& [reason, v] : rejected) r[reason] = v;
  return j;
}

}  // namespace hfc::monitor
