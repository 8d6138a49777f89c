#include "tools/scenario_generator.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hfc::tools {
namespace {

using testing::HasSubstr;

/// A base scenario's airframes: three distinct ones (mass 2.0, 2.1, 2.2 kg; arm 0.3, 0.31, 0.32 m; ...).
std::vector<AirframeParams> base_airframes() {
  std::vector<AirframeParams> base;
  for (int i = 0; i < 3; ++i) {
    AirframeParams a;
    a.mass = 2.0 + 0.1 * i;
    a.arm_length = 0.3 + 0.01 * i;
    a.inertia = Vec3(1.2 + 0.01 * i, 1.3, 2.5);
    a.drag = 1.0e-2 + 1.0e-3 * i;
    a.yaw_coefficient = 5.0e-2 + 1.0e-3 * i;
    base.push_back(a);
  }
  return base;
}

GeneratorParams params(int n, FormationKind f = FormationKind::kCircle, GraphKind g = GraphKind::kDirectedRing) {
  GeneratorParams p;
  p.uavs = n;
  p.formation = f;
  p.graph = g;
  p.base_airframes = base_airframes();
  return p;
}

/// The option a GeneratorError names, and its message ("" if nothing was thrown).
template <typename F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const GeneratorError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioGenerator, CircleOfSixWithSpacingThreeIsThePapersReference) {
  // Given N = 6 on a circle, neighbours 3 m apart
  const FormationLayout f = make_formation(params(6));
  // Then r = 3 / (2 sin 30 deg) = 3 m and dphi = 60 deg: config/paper.yaml's reference
  EXPECT_NEAR(f.radius, 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(f.phase_step_deg, 60.0);
  const auto refs = f.reference_at_start();
  EXPECT_NEAR((refs[0] - refs[1]).norm(), 3.0, 1e-12);
  EXPECT_NEAR(refs[1](0), 1.5, 1e-12);
  for (const auto& d : f.offsets) EXPECT_EQ(d, Vec3::Zero());
}

TEST(ScenarioGenerator, GridIsRowMajorCentredWithZeroPhaseStep) {
  // Given 5 UAVs in a grid 2 m apart: 3 columns (ceil sqrt 5), rows of 3 and 2
  GeneratorParams p = params(5, FormationKind::kGrid);
  p.spacing = 2.0;
  const FormationLayout f = make_formation(p);
  // Then dphi = 0, r = the paper's 3 m, and the offsets are (0,0) (2,0) (4,0) (0,2) (2,2) minus their mean (1.6, 0.8)
  EXPECT_DOUBLE_EQ(f.phase_step_deg, 0.0);
  EXPECT_DOUBLE_EQ(f.radius, 3.0);
  EXPECT_TRUE(f.offsets[0].isApprox(Vec3(-1.6, -0.8, 0.0), 1e-12));
  EXPECT_TRUE(f.offsets[2].isApprox(Vec3(2.4, -0.8, 0.0), 1e-12));
  EXPECT_TRUE(f.offsets[4].isApprox(Vec3(0.4, 1.2, 0.0), 1e-12));
}

TEST(ScenarioGenerator, WedgeAlternatesArmsBehindTheApex) {
  GeneratorParams p = params(3, FormationKind::kWedge);
  p.spacing = std::sqrt(2.0);  // arms at 45 deg: each rank 1 m back and 1 m aside
  const FormationLayout f = make_formation(p);
  // Raw (0,0) (-1,1) (-1,-1), mean (-2/3, 0)
  EXPECT_NEAR(f.offsets[0](0), 2.0 / 3.0, 1e-6);
  EXPECT_NEAR(f.offsets[1](1), 1.0, 1e-6);
  EXPECT_NEAR(f.offsets[2](1), -1.0, 1e-6);
  EXPECT_NEAR(f.offsets[2](0), -1.0 / 3.0, 1e-6);
}

TEST(ScenarioGenerator, RefusesAFormationCloserThanTheMinimumSeparation) {
  GeneratorParams p = params(4, FormationKind::kLine);
  p.spacing = 0.4;
  p.min_separation = 0.5;
  EXPECT_THAT(refusal([&] { make_formation(p); }), HasSubstr("--spacing: the line formation puts two references 0.4 m apart"));
  p.uavs = 1;
  EXPECT_THAT(refusal([&] { make_formation(p); }), HasSubstr("--uavs: must be 2..1000"));
}

TEST(ScenarioGenerator, RingsAreThePapersDirectedRingAndItsBidirectionalTwin) {
  const auto refs = make_formation(params(6)).reference_at_start();
  const Eigen::MatrixXd directed = make_adjacency(params(6), refs);
  // UAV 1 hears UAV 6, UAV i hears UAV i-1: config/paper.yaml's adjacency
  EXPECT_EQ(directed(0, 5), 1.0);
  EXPECT_EQ(directed(3, 2), 1.0);
  EXPECT_EQ(directed.sum(), 6.0);
  const Eigen::MatrixXd both = make_adjacency(params(6, FormationKind::kCircle, GraphKind::kBidirectionalRing), refs);
  EXPECT_EQ(both, both.transpose());
  EXPECT_EQ(both(0, 1) + both(0, 5), 2.0);
  EXPECT_EQ(both.sum(), 12.0);
}

TEST(ScenarioGenerator, NearestNeighboursHearTheClosestReferencesLowerIndexOnTies) {
  // Given a line of 4 at 1 m: y = -1.5, -0.5, 0.5, 1.5
  GeneratorParams p = params(4, FormationKind::kLine, GraphKind::kNearest);
  p.spacing = 1.0;
  p.k = 1;
  const auto refs = make_formation(p).reference_at_start();
  const Eigen::MatrixXd a = make_adjacency(p, refs);
  // Then UAV 1 hears 2, UAV 2 hears 1 (tie between 1 and 3: the lower index), UAV 3 hears 2, UAV 4 hears 3
  EXPECT_EQ(a(0, 1), 1.0);
  EXPECT_EQ(a(1, 0), 1.0);
  EXPECT_EQ(a(2, 1), 1.0);
  EXPECT_EQ(a(3, 2), 1.0);
  EXPECT_EQ(a.sum(), 4.0);
  // And that graph is not strongly connected (1 and 2 hear only each other): refused naming --k and Lemma 1
  EXPECT_THAT(refusal([&] { make_graph(p, refs); }), HasSubstr("--k: the 1-nearest-neighbour graph of this line fails Lemma 1"));
  EXPECT_THAT(refusal([&] { make_graph(p, refs); }), HasSubstr("not strongly connected"));
  p.k = 4;
  EXPECT_THAT(refusal([&] { make_adjacency(p, refs); }), HasSubstr("--k: 4 nearest neighbours need 1 <= k <= N-1 = 3"));
}

TEST(ScenarioGenerator, RandomGraphHasTheDegreeIsStronglyConnectedAndFollowsTheSeed) {
  GeneratorParams p = params(25, FormationKind::kCircle, GraphKind::kRandom);
  p.degree = 3;
  const auto refs = make_formation(p).reference_at_start();
  const FormationGraph g = make_graph(p, refs);
  for (int i = 0; i < 25; ++i) {
    EXPECT_EQ(g.adjacency().row(i).sum(), 3.0) << "UAV " << i + 1;
    EXPECT_EQ(g.adjacency()(i, i), 0.0);
  }
  EXPECT_GT(g.lemma1_Q_min_eigenvalue(), 0.0);
  EXPECT_EQ(make_adjacency(p, refs), g.adjacency());  // same seed, same graph
  p.seed = 2;
  EXPECT_NE(make_adjacency(p, refs), g.adjacency());
  p.degree = 25;
  EXPECT_THAT(refusal([&] { make_adjacency(p, refs); }), HasSubstr("--degree: in-degree 25 needs 1 <= degree <= N-1 = 24"));
}

TEST(ScenarioGenerator, PinningIsEveryUavOrTheFirstOnly) {
  GeneratorParams p = params(5);
  p.pin_all = false;
  const FormationGraph g = make_graph(p, make_formation(p).reference_at_start());
  EXPECT_EQ(g.pinning(), (Eigen::VectorXd(5) << 1, 0, 0, 0, 0).finished());
}

TEST(ScenarioGenerator, BaseAirframesRepeatCyclicallyOrSpreadWithinTheBound) {
  GeneratorParams p = params(13);
  const auto rows = make_airframes(p);
  // Of a base of three: UAV 4, 7, 10 and 13 are its first airframe, UAV 9 its third (m = 2.2, J_x = 1.22)
  EXPECT_DOUBLE_EQ(rows[3].mass, 2.0);
  EXPECT_DOUBLE_EQ(rows[12].arm_length, 0.3);
  EXPECT_DOUBLE_EQ(rows[8].mass, 2.2);
  EXPECT_DOUBLE_EQ(rows[8].inertia(0), 1.22);
  EXPECT_DOUBLE_EQ(rows[8].drag, 1.2e-2);
  EXPECT_DOUBLE_EQ(rows[7].yaw_coefficient, 5.1e-2);
  p.airframes = AirframeKind::kSpread;
  p.airframe_spread = 0.1;
  const auto spread = make_airframes(p);
  bool any_differs = false;
  for (int i = 0; i < 13; ++i) {
    const AirframeParams& row = p.base_airframes[static_cast<size_t>(i % 3)];
    EXPECT_LE(std::abs(spread[static_cast<size_t>(i)].mass / row.mass - 1.0), 0.1 + 1e-3) << "UAV " << i + 1;
    EXPECT_LE(std::abs(spread[static_cast<size_t>(i)].yaw_coefficient / row.yaw_coefficient - 1.0), 0.1 + 1e-3);
    any_differs = any_differs || spread[static_cast<size_t>(i)].mass != row.mass;
  }
  EXPECT_TRUE(any_differs);
  p.airframe_spread = 0.5;
  EXPECT_THAT(refusal([&] { make_airframes(p); }), HasSubstr("--airframe-spread: must be in [0, 0.5)"));
  p.airframe_spread = 0.1;
  p.base_airframes.clear();
  EXPECT_THAT(refusal([&] { make_airframes(p); }), HasSubstr("--base: the base scenario has no uavs"));
}

TEST(ScenarioGenerator, InitialPositionsKeepTheirDistanceAndStayNearTheirReference) {
  GeneratorParams p = params(100, FormationKind::kGrid);
  p.spacing = 1.0;
  p.initial_spread = 1.5;
  p.min_separation = 0.6;
  const auto refs = make_formation(p).reference_at_start();
  const auto x0 = make_initial_positions(p, refs);
  ASSERT_EQ(x0.size(), 100u);
  for (size_t i = 0; i < x0.size(); ++i) {
    EXPECT_EQ(x0[i](2), 0.0);
    EXPECT_LE(std::hypot(x0[i](0) - refs[i](0), x0[i](1) - refs[i](1)), 1.5 + 1e-3);
    for (size_t j = 0; j < i; ++j) EXPECT_GE((x0[i] - x0[j]).norm(), 0.6) << i + 1 << " and " << j + 1;
  }
}

TEST(ScenarioGenerator, RefusesInitialPositionsThatCannotBeSeparated) {
  // Given references 1 m apart, no spread, and 1.5 m wanted between initial positions (the references
  // themselves only need 1 m < 1.5 m to be refused by --spacing, so check the placement alone)
  GeneratorParams p = params(4, FormationKind::kLine);
  p.spacing = 1.0;
  p.initial_spread = 0.0;
  p.min_separation = 1.5;
  GeneratorParams line = params(4, FormationKind::kLine);
  line.spacing = 1.0;
  const auto refs = make_formation(line).reference_at_start();
  EXPECT_THAT(refusal([&] { make_initial_positions(p, refs); }),
              HasSubstr("--min-separation: cannot place UAV 2 at least 1.5 m from the others within --initial-spread 0 m"));
  // And a spread too small for 9 UAVs in one spot
  p.initial_spread = 0.3;
  EXPECT_THAT(refusal([&] { make_initial_positions(p, std::vector<Vec3>(9, Vec3::Zero())); }),
              HasSubstr("--min-separation: cannot place UAV"));
}

TEST(ScenarioGenerator, YamlIsTheSameForTheSameSeedAndNamesEveryChoice) {
  GeneratorParams p = params(7, FormationKind::kGrid, GraphKind::kRandom);
  p.airframes = AirframeKind::kSpread;
  p.seed = 42;
  const YamlHeader h{"hfc_scenario -n 7", "g7", "../config/paper.yaml"};
  const std::string a = to_yaml(generate(p), h);
  EXPECT_EQ(a, to_yaml(generate(p), h));
  EXPECT_THAT(a, HasSubstr("# Generated by hfc_scenario, seed 42, with the command line\n#   hfc_scenario -n 7\n"));
  EXPECT_THAT(a, HasSubstr("\nextends: ../config/paper.yaml\nname: g7\n"));
  EXPECT_THAT(a, HasSubstr("  phase_step_deg: 0\n"));
  EXPECT_THAT(a, HasSubstr("  - {id: 7, "));
  EXPECT_THAT(a, HasSubstr("formation_offset: ["));
  p.seed = 43;
  const std::string b = to_yaml(generate(p), h);
  EXPECT_NE(a.substr(a.find("schema:")), b.substr(b.find("schema:")));
}

TEST(ScenarioGenerator, LargerCirclesFlyAtTheBasesSpeedNotItsAngularRate) {
  // Given the paper's base (r = 3 m, w = 0.08 rad/s: 0.24 m/s) and 100 UAVs 3 m apart (r = 47.75 m)
  const FormationLayout f = make_formation(params(100));
  // Then w = 0.24 / r, so r w^2 = 0.0012 m/s^2; at the base's w it would be 0.31, beyond tau_u = 0.19
  EXPECT_NEAR(f.radius * f.omega, 0.24, 1e-12);
  EXPECT_NEAR(f.radius * f.omega * f.omega, 0.24 * 0.24 / f.radius, 1e-15);
  // And N = 6 keeps the paper's w exactly
  EXPECT_NEAR(make_formation(params(6)).omega, 0.08, 1e-15);
  // And a base turning the other way keeps its direction
  GeneratorParams cw = params(100);
  cw.base_omega = -0.08;
  EXPECT_NEAR(make_formation(cw).omega, -f.omega, 1e-15);
}

TEST(ScenarioGenerator, RefusesAReferenceAccelerationThatLeavesEq18TooLittleRoom) {
  // Given 100 UAVs on r = 47.75 m and tau_u = 0.19 m/s^2: the limit is r w^2 <= 0.25 tau_u, so
  // speed <= sqrt(0.0475 r) = 1.506 m/s
  GeneratorParams p = params(100);
  p.speed = 1.50;
  EXPECT_NO_THROW(make_formation(p));
  p.speed = 1.52;
  EXPECT_THAT(refusal([&] { make_formation(p); }),
              HasSubstr("--speed: references at 1.52 m/s on a circle of r = 47.75 m accelerate at r w^2 = 0.04838 m/s^2, "
                        "more than 0.25 of the virtual agent's tau_u = 0.19 m/s^2 (Eq 18); at most 1.506 m/s"));
  // And the paper's own w on that circle (3.82 m/s) is refused without --speed when the base says so
  GeneratorParams fast = params(100);
  fast.base_radius = 47.75433781364644;
  EXPECT_THAT(refusal([&] { make_formation(fast); }), HasSubstr("--speed: references at 3.82 m/s"));
  // And a smaller tau_u lowers the limit
  p.speed = 1.0;
  p.tau_u = 0.05;
  EXPECT_THAT(refusal([&] { make_formation(p); }), HasSubstr("at most 0.7726 m/s"));
  // And speed must be a speed; a centre at rest cannot be given one
  p.speed = -1.0;
  EXPECT_THAT(refusal([&] { make_formation(p); }), HasSubstr("--speed: must be >= 0 m/s"));
  GeneratorParams still = params(9, FormationKind::kGrid);
  still.radius = 0.0;
  EXPECT_NEAR(make_formation(still).omega, 0.08, 1e-15);
  still.speed = 0.5;
  EXPECT_THAT(refusal([&] { make_formation(still); }), HasSubstr("--speed: the formation's centre does not move"));
}

TEST(ScenarioGenerator, YamlWritesTheSpeedsAngularRateAndCapsAnIdentityActivation) {
  const YamlHeader h{"hfc_scenario -n 100", "g100", "../config/paper.yaml"};
  GeneratorParams p = params(100);
  p.phi_max = 12.5;
  const std::string a = to_yaml(generate(p), h);
  EXPECT_THAT(a, HasSubstr("reference:\n  radius: 47.75433781364644\n  omega: 0.005025721452500527\n  phase_step_deg: 3.6\n"));
  EXPECT_THAT(a, HasSubstr("at 0.24 m/s along the circle (r w^2 = 0.001206 m/s^2"));
  // The base's phi_max, with the cap that equals the identity below it
  EXPECT_THAT(a, HasSubstr("observer:\n  activation: norm_capped\n  phi_max: 12.5\n"));
  // A base that chose its activation keeps it
  p.base_identity_activation = false;
  EXPECT_THAT(to_yaml(generate(p), h), testing::Not(HasSubstr("observer:")));
}

TEST(ScenarioGenerator, StreamsAreSeparatePerPart) {
  // Changing the graph does not move the initial positions: each part draws from its own stream
  GeneratorParams p = params(12, FormationKind::kCircle, GraphKind::kRandom);
  const GeneratedScenario a = generate(p);
  p.degree = 4;
  const GeneratedScenario b = generate(p);
  EXPECT_NE(a.adjacency, b.adjacency);
  EXPECT_EQ(a.initial_positions, b.initial_positions);
  auto r1 = stream(1, 0), r2 = stream(1, 1);
  EXPECT_NE(r1(), r2());
  auto r = stream(7, 3);
  for (int i = 0; i < 1000; ++i) {
    const int v = uniform_int(r, 6);
    ASSERT_GE(v, 0);
    ASSERT_LT(v, 6);
    const double u = uniform01(r);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

}  // namespace
}  // namespace hfc::tools
