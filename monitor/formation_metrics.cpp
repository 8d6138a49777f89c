#include "monitor/formation_metrics.hpp"

#include <cmath>

namespace hfc::monitor {

StackedNorms stacked_norms(std::span<const UavRecord> uavs) {
  StackedNorms n;
  for (const UavRecord& r : uavs) {
    n.delta_x_bar += r.delta_x_bar.squaredNorm();
    n.s_bar += r.s_bar.squaredNorm();
    n.x_tilde += r.x_tilde.squaredNorm();
    n.s_tilde += r.s_tilde.squaredNorm();
    n.w_tilde += (r.w_true - r.w_hat).squaredNorm();
    n.delta_x_a += r.delta_x_a.squaredNorm();
    n.delta_x_p += r.delta_x_p.squaredNorm();
    n.s_a += r.s_a.squaredNorm();
    n.s_p += r.s_p.squaredNorm();
    n.formation_error += (r.state.position() - r.reference).squaredNorm();
  }
  for (double* v : {&n.delta_x_bar, &n.s_bar, &n.x_tilde, &n.s_tilde, &n.w_tilde, &n.delta_x_a, &n.delta_x_p,
                    &n.s_a, &n.s_p, &n.formation_error})
    *v = std::sqrt(*v);
  return n;
}

}  // namespace hfc::monitor
