#pragma once
// The monitor tests' small graph: UAV i hears UAV i-1 (UAV 1 hears UAV 3), every b_i = 1.
#include "common/formation_graph.hpp"

namespace hfc::monitor {

inline FormationGraph ring3() {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(3, 3);
  a(0, 2) = a(1, 0) = a(2, 1) = 1.0;
  return FormationGraph(a, Eigen::VectorXd::Ones(3));
}

}  // namespace hfc::monitor
