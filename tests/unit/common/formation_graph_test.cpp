#include "common/formation_graph.hpp"

#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hfc {
namespace {

Eigen::MatrixXd directed_ring(int n) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) a(i, (i + n - 1) % n) = 1.0;  // UAV i receives from UAV i-1
  return a;
}

std::string error_of(const Eigen::MatrixXd& a, const Eigen::VectorXd& b) {
  try {
    FormationGraph g(a, b);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(FormationGraph, DirectedRingLaplacianIsDegreeMinusAdjacency) {
  const FormationGraph g(directed_ring(6), Eigen::VectorXd::Ones(6));
  const Eigen::MatrixXd L = g.laplacian();
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      const double expected = i == j ? 1.0 : (j == (i + 5) % 6 ? -1.0 : 0.0);
      EXPECT_EQ(L(i, j), expected) << i << "," << j;
    }
  }
  EXPECT_EQ(g.in_neighbours(0).size(), 1u);
  EXPECT_EQ(g.in_neighbours(0)[0].index, 5);
  EXPECT_EQ(g.in_neighbours(3)[0].index, 2);
}

TEST(FormationGraph, DirectedRingLemma1GivesIdentityP) {
  // Row sums of L are 0, so (L + I) 1 = 1: q = 1, P = I, and Q = (L+I) + (L+I)^T has 4 on the
  // diagonal and -1 towards both ring neighbours; its eigenvalues are 4 - 2 cos(2 pi k / 6) >= 2.
  const FormationGraph g(directed_ring(6), Eigen::VectorXd::Ones(6));
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(g.lemma1_q()(i), 1.0, 1e-14);
  EXPECT_TRUE(g.lemma1_P().isApprox(Eigen::MatrixXd::Identity(6, 6), 1e-14));
  EXPECT_NEAR(g.lemma1_Q()(0, 0), 4.0, 1e-14);
  EXPECT_NEAR(g.lemma1_Q()(0, 5), -1.0, 1e-14);
  EXPECT_NEAR(g.lemma1_Q()(0, 1), -1.0, 1e-14);
  EXPECT_NEAR(g.lemma1_Q()(0, 2), 0.0, 1e-14);
  EXPECT_NEAR(g.lemma1_Q_min_eigenvalue(), 2.0, 1e-12);
}

TEST(FormationGraph, SinglePinnedRingHasHandComputedQ) {
  // 3-UAV directed ring, only b_1 = 1.  L + B = [[2,0,-1],[-1,1,0],[0,-1,1]];
  // solving (L+B) q = 1: q_2 = 1 + q_1, q_3 = 1 + q_2, 2 q_1 - q_3 = 1  ->  q = [3, 4, 5].
  Eigen::VectorXd b(3);
  b << 1, 0, 0;
  const FormationGraph g(directed_ring(3), b);
  EXPECT_NEAR(g.lemma1_q()(0), 3.0, 1e-12);
  EXPECT_NEAR(g.lemma1_q()(1), 4.0, 1e-12);
  EXPECT_NEAR(g.lemma1_q()(2), 5.0, 1e-12);
  EXPECT_NEAR(g.lemma1_P()(2, 2), 0.2, 1e-12);
  EXPECT_GT(g.lemma1_Q_min_eigenvalue(), 0.0);
}

TEST(FormationGraph, RefusesAGraphThatIsNotStronglyConnected) {
  Eigen::MatrixXd chain = Eigen::MatrixXd::Zero(3, 3);
  chain(1, 0) = 1;  // 2 hears 1, 3 hears 2, nobody hears 3
  chain(2, 1) = 1;
  EXPECT_THAT(error_of(chain, Eigen::VectorXd::Ones(3)), testing::HasSubstr("not strongly connected"));
  EXPECT_THAT(error_of(chain, Eigen::VectorXd::Ones(3)), testing::HasSubstr("UAV 1 never hears from UAV(s) 2, 3"));
  EXPECT_FALSE(FormationGraph::is_strongly_connected(chain));
  EXPECT_TRUE(FormationGraph::is_strongly_connected(directed_ring(4)));
}

TEST(FormationGraph, RefusesNoPinningSelfLoopsNegativeWeightsAndBadSizes) {
  EXPECT_THAT(error_of(directed_ring(3), Eigen::VectorXd::Zero(3)), testing::HasSubstr("at least one b_i > 0"));
  Eigen::MatrixXd loop = directed_ring(3);
  loop(1, 1) = 1;
  EXPECT_THAT(error_of(loop, Eigen::VectorXd::Ones(3)), testing::HasSubstr("self-loop at UAV 2"));
  Eigen::MatrixXd neg = directed_ring(3);
  neg(0, 1) = -1;
  EXPECT_THAT(error_of(neg, Eigen::VectorXd::Ones(3)), testing::HasSubstr("must be >= 0"));
  EXPECT_THAT(error_of(directed_ring(3), Eigen::VectorXd::Ones(4)), testing::HasSubstr("pinning has 4 entries"));
  EXPECT_THAT(error_of(Eigen::MatrixXd::Zero(1, 1), Eigen::VectorXd::Ones(1)), testing::HasSubstr("at least 2"));
}

}  // namespace
}  // namespace hfc
