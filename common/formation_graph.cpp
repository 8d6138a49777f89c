#include "common/formation_graph.hpp"

#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

namespace hfc {
namespace {

// Indices (1-based, for messages) that cannot be reached from node 0 in the given direction.
std::vector<int> unreachable_from_first(const Eigen::MatrixXd& adjacency, bool follow_out_edges) {
  const int n = static_cast<int>(adjacency.rows());
  std::vector<bool> seen(static_cast<size_t>(n), false);
  std::vector<int> stack{0};
  seen[0] = true;
  while (!stack.empty()) {
    const int u = stack.back();
    stack.pop_back();
    for (int w = 0; w < n; ++w) {
      // a_wu > 0: w receives from u, so information flows u -> w.
      const double a = follow_out_edges ? adjacency(w, u) : adjacency(u, w);
      if (a > 0.0 && !seen[static_cast<size_t>(w)]) {
        seen[static_cast<size_t>(w)] = true;
        stack.push_back(w);
      }
    }
  }
  std::vector<int> missing;
  for (int i = 0; i < n; ++i)
    if (!seen[static_cast<size_t>(i)]) missing.push_back(i + 1);
  return missing;
}

std::string join(const std::vector<int>& ids) {
  std::ostringstream os;
  for (size_t k = 0; k < ids.size(); ++k) os << (k ? ", " : "") << ids[k];
  return os.str();
}

}  // namespace

bool FormationGraph::is_strongly_connected(const Eigen::MatrixXd& adjacency) {
  if (adjacency.rows() == 0) return false;
  return unreachable_from_first(adjacency, true).empty() && unreachable_from_first(adjacency, false).empty();
}

FormationGraph::FormationGraph(Eigen::MatrixXd adjacency, Eigen::VectorXd pinning)
    : adjacency_(std::move(adjacency)), pinning_(std::move(pinning)) {
  const Eigen::Index n = adjacency_.rows();
  if (n < 2) throw std::invalid_argument("graph needs at least 2 UAVs (N > 1), got " + std::to_string(n));
  if (adjacency_.cols() != n)
    throw std::invalid_argument("adjacency must be square, got " + std::to_string(n) + "x" +
                                std::to_string(adjacency_.cols()));
  if (pinning_.size() != n)
    throw std::invalid_argument("pinning has " + std::to_string(pinning_.size()) + " entries, adjacency has " +
                                std::to_string(n) + " rows");
  for (Eigen::Index i = 0; i < n; ++i) {
    if (adjacency_(i, i) != 0.0)
      throw std::invalid_argument("adjacency has a self-loop at UAV " + std::to_string(i + 1));
    for (Eigen::Index j = 0; j < n; ++j)
      if (!(adjacency_(i, j) >= 0.0))
        throw std::invalid_argument("adjacency entry (" + std::to_string(i + 1) + "," + std::to_string(j + 1) +
                                    ") must be >= 0");
    if (!(pinning_(i) >= 0.0)) throw std::invalid_argument("pinning b_" + std::to_string(i + 1) + " must be >= 0");
  }
  if (pinning_.maxCoeff() <= 0.0) throw std::invalid_argument("Lemma 1 needs at least one b_i > 0, all are 0");

  const auto cannot_send = unreachable_from_first(adjacency_, true);
  const auto cannot_reach = unreachable_from_first(adjacency_, false);
  if (!cannot_send.empty() || !cannot_reach.empty()) {
    std::ostringstream os;
    os << "graph is not strongly connected:";
    if (!cannot_send.empty()) os << " UAV(s) " << join(cannot_send) << " never hear from UAV 1;";
    if (!cannot_reach.empty()) os << " UAV 1 never hears from UAV(s) " << join(cannot_reach) << ";";
    throw std::invalid_argument(os.str());
  }

  in_neighbours_.resize(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      if (adjacency_(i, j) > 0.0)
        in_neighbours_[static_cast<size_t>(i)].push_back({static_cast<int>(j), adjacency_(i, j)});

  // Lemma 1.
  const Eigen::MatrixXd LB = laplacian() + Eigen::MatrixXd(pinning_.asDiagonal());
  Eigen::FullPivLU<Eigen::MatrixXd> lu(LB);
  if (!lu.isInvertible()) throw std::invalid_argument("Lemma 1: L + B is singular");
  q_ = lu.solve(Eigen::VectorXd::Ones(n));
  if (q_.minCoeff() <= 0.0)
    throw std::invalid_argument("Lemma 1: q = (L+B)^-1 1 has a non-positive entry, so P is not positive definite");
  P_ = Eigen::MatrixXd(q_.cwiseInverse().asDiagonal());
  Q_ = P_ * LB + LB.transpose() * P_;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Q_);
  q_min_eig_ = eig.eigenvalues().minCoeff();
  if (!(q_min_eig_ > 0.0))
    throw std::invalid_argument("Lemma 1: Q = P(L+B) + (L+B)^T P is not positive definite (min eigenvalue " +
                                std::to_string(q_min_eig_) + ")");
}

Eigen::MatrixXd FormationGraph::laplacian() const {
  Eigen::MatrixXd L = -adjacency_;
  L.diagonal() = adjacency_.rowwise().sum();
  return L;
}

}  // namespace hfc
