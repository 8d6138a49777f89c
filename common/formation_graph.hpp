#pragma once
// Communication graph of the swarm (Section 2.2 of Fei, Sun & Shi).
//
//   A = [a_ij] >= 0, a_ij > 0 iff UAV i receives from UAV j (no self-loops),
//   D = diag(deg_in(i)), deg_in(i) = sum_j a_ij,   L = D - A,   B = diag(b_i) >= 0 (pinning).
//   Lemma 1: for a strongly connected graph and B with at least one b_i > 0,
//     q = (L + B)^{-1} 1_N,  P = diag(1/q_i) > 0,  Q = P (L + B) + (L + B)^T P > 0.
//
// The constructor refuses a graph for which any of this fails, with a message that names the
// reason (for example the UAVs that cannot be reached), so a bad topology never reaches the loop.
// UAVs are indexed 0..N-1 here; user-facing ids are 1..N.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace hfc {

struct InNeighbour {
  int index = 0;        ///< 0-based index j of the UAV that i receives from.
  double weight = 0.0;  ///< a_ij > 0.
};

class FormationGraph {
 public:
  /// Throws std::invalid_argument naming the reason when the graph fails any check above.
  FormationGraph(Eigen::MatrixXd adjacency, Eigen::VectorXd pinning);

  int size() const { return static_cast<int>(adjacency_.rows()); }
  const Eigen::MatrixXd& adjacency() const { return adjacency_; }
  const Eigen::VectorXd& pinning() const { return pinning_; }
  Eigen::MatrixXd laplacian() const;                  ///< L = D - A.
  const std::vector<InNeighbour>& in_neighbours(int i) const { return in_neighbours_.at(static_cast<size_t>(i)); }

  /// Lemma 1 quantities, computed once at construction.
  const Eigen::VectorXd& lemma1_q() const { return q_; }
  const Eigen::MatrixXd& lemma1_P() const { return P_; }
  const Eigen::MatrixXd& lemma1_Q() const { return Q_; }
  double lemma1_Q_min_eigenvalue() const { return q_min_eig_; }

  /// Directed reachability: true iff every UAV reaches every other along received-from edges.
  static bool is_strongly_connected(const Eigen::MatrixXd& adjacency);

 private:
  Eigen::MatrixXd adjacency_;
  Eigen::VectorXd pinning_;
  std::vector<std::vector<InNeighbour>> in_neighbours_;
  Eigen::VectorXd q_;
  Eigen::MatrixXd P_;
  Eigen::MatrixXd Q_;
  double q_min_eig_ = 0.0;
};

}  // namespace hfc
