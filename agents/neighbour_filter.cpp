#include "agents/neighbour_filter.hpp"

#include <cmath>
#include <limits>

namespace hfc::agents {

NeighbourFilter::NeighbourFilter(int uav_id, const std::vector<InNeighbour>& neighbours, const FaultsConfig& faults,
                                 double t_step)
    : stale_steps_limit_(static_cast<std::int64_t>(std::floor(faults.stale_after / t_step + 1e-9))) {
  for (const InNeighbour& n : neighbours) {
    Slot s;
    s.id = n.index + 1;
    s.weight = n.weight;
    auto it = faults.edges.find({s.id, uav_id});
    if (it != faults.edges.end()) s.faults = LinkFaults(it->second, faults.seed, edge_stream(s.id, uav_id), t_step);
    slots_.push_back(s);
  }
}

NeighbourFilter::Want NeighbourFilter::want(size_t j, std::int64_t k) {
  Slot& s = slots_[j];
  Want w;
  w.step = k - s.faults.delay_steps();
  w.dropped = w.step >= 0 && s.faults.dropped(w.step);
  return w;
}

void NeighbourFilter::deliver(size_t j, std::int64_t step, const VirtualError& e) {
  Slot& s = slots_[j];
  if (s.has && step <= s.step) return;  // never go back in time
  s.has = true;
  s.step = step;
  s.error = e;
}

std::int64_t NeighbourFilter::age_steps(size_t j, std::int64_t k) const {
  const Slot& s = slots_[j];
  if (!s.has) return std::numeric_limits<std::int64_t>::max();
  return (k - s.faults.delay_steps()) - s.step;
}

std::span<const NeighbourError> NeighbourFilter::inputs(std::int64_t k) {
  inputs_.clear();
  for (size_t j = 0; j < slots_.size(); ++j) {
    Slot& s = slots_[j];
    if (s.has && age_steps(j, k) <= stale_steps_limit_) {
      inputs_.push_back({s.weight, s.error});
    } else {
      ++s.stale_steps;  // out of Eq (14) this step
    }
  }
  return inputs_;
}

}  // namespace hfc::agents
