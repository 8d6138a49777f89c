#include "monitor/swarm_status.hpp"

namespace hfc::monitor {

SwarmStatus::SwarmStatus(const FormationGraph& graph, std::uint64_t fault_seed) : graph_(graph), seed_(fault_seed) {}

bool SwarmStatus::on_agent(const AgentStatusSample& s) {
  if (s.uav_id < 1 || s.uav_id > graph_.size() || (s.topic_uav != 0 && s.topic_uav != s.uav_id)) {
    ++ignored_;
    return false;
  }
  latest_[s.uav_id] = s;
  generations_[{s.uav_id, s.pid, s.start_step}] = s;
  return true;
}

const AgentStatusSample* SwarmStatus::agent(int uav) const {
  const auto it = latest_.find(uav);
  return it == latest_.end() ? nullptr : &it->second;
}

FaultReport SwarmStatus::fault_report() const {
  FaultReport rep = FaultReport::for_graph(seed_, graph_);
  for (const auto& [key, st] : generations_) {
    std::vector<std::pair<int, FaultReport::Edge>> in_edges;
    for (const AgentStatusSample::Edge& e : st.edges) in_edges.emplace_back(e.from_uav, e.faults);
    rep.add_agent(st.uav_id, in_edges, st.state_link);
  }
  if (plant_) {
    for (const auto& [id, c] : plant_->commands) rep.command[id] = c;
    rep.set_rejected(plant_->rejected);
  }
  return rep;
}

std::vector<ConsoleSnapshot::Edge> SwarmStatus::edges() const {
  std::vector<ConsoleSnapshot::Edge> v;
  for (int i = 0; i < graph_.size(); ++i) {
    const AgentStatusSample* a = agent(i + 1);
    for (const InNeighbour& nb : graph_.in_neighbours(i)) {
      ConsoleSnapshot::Edge e{nb.index + 1, i + 1, 0.0, 0.0, 0, EdgeState::kUnknown};
      if (a)
        for (const AgentStatusSample::Edge& h : a->edges)
          if (h.from_uav == nb.index + 1) e = {h.from_uav, i + 1, h.rate_hz, h.age_s, h.drops, h.state};
      v.push_back(e);
    }
  }
  return v;
}

std::uint64_t SwarmStatus::rejected() const {
  std::uint64_t n = 0;
  if (plant_)
    for (int r = 1; r < kCommandRejectReasons; ++r) n += plant_->rejected[r];
  return n;
}

std::uint64_t SwarmStatus::injected() const {
  const FaultReport f = fault_report();
  std::uint64_t n = 0;
  auto add = [&n](const FaultReport::Link& l) { n += l.dropped_iid + l.dropped_burst + l.dropped_blackout; };
  for (const auto& [e, c] : f.edges) add(c);
  for (const auto& [id, c] : f.command) add(c);
  for (const auto& [id, c] : f.state) add(c);
  return n;
}

}  // namespace hfc::monitor
