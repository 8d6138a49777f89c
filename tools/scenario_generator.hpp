#pragma once
// hfc_scenario's pure core: a scenario for N UAVs from a few choices and a seed, as the YAML text of a
// file that extends config/paper.yaml (docs/tools.md).  No I/O; the same parameters and seed give the
// same bytes (the random draws use their own arithmetic over std::mt19937_64, whose output the
// standard fixes, not std::uniform_*_distribution, whose output is up to the library).
//
// What the reference model can express (common/formation_reference.hpp): UAV i follows
//   x^d_i(t) = [r cos(w t + (i-1) dphi), r sin(w t + (i-1) dphi), z0 + c t] + d_i      (Eq 46 + d_i)
// so a formation is a radius r, a phase step dphi and the offsets d_i:
//   circle: N UAVs evenly on the circle (dphi = 360/N deg, d_i = 0), r such that neighbours are
//           `spacing` apart; N = 6 and spacing 3 m is the paper's formation exactly;
//   grid, line, wedge: dphi = 0, so every UAV shares one point of the circle of radius `radius`, and the
//           offsets d_i (spacing apart, centred on that point) give the shape, translated rigidly.
// The formation flies at a chosen speed along its circle (w = speed / r; default the base's r w, the
// paper's 0.24 m/s), and two limits of the paper's laws decide what a larger formation may be
// (docs/tools.md, "What a generated formation can fly"):
//   - Eq (18) saturates the virtual agent's input at tau_u per axis, and its nominal law feeds the
//     reference acceleration r w^2 forward, so r w^2 must leave most of tau_u to the feedback: the
//     generator refuses r w^2 > kMaxReferenceAccelShare tau_u;
//   - the identity activation's NN adaptation mode runs at sqrt(eta1 ||[x; v]||^2), which rises with the
//     distance from the origin (docs/deviations.md, item 6), so a base with the identity activation gets
//     norm_capped with the base's phi_max, which equals the identity while ||[x; v]|| <= phi_max.
// World frame, z up.
#include <cstdint>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/airframe_params.hpp"
#include "common/eigen_types.hpp"
#include "common/formation_graph.hpp"

namespace hfc::tools {

enum class FormationKind { kCircle, kGrid, kLine, kWedge };
enum class GraphKind { kDirectedRing, kBidirectionalRing, kNearest, kRandom };
enum class AirframeKind { kBase, kSpread };

/// A choice that cannot be met, naming the command-line option that made it so ("--k", "--min-separation").
class GeneratorError : public std::invalid_argument {
 public:
  GeneratorError(std::string option, const std::string& message)
      : std::invalid_argument(option + ": " + message), option_(std::move(option)) {}
  const std::string& option() const { return option_; }

 private:
  std::string option_;
};

struct GeneratorParams {
  int uavs = 6;                                     ///< N, 2..1000 (the loader's limits.max_uavs)
  FormationKind formation = FormationKind::kCircle;
  double spacing = 3.0;                             ///< [m] between neighbouring references, > 0
  double radius = 3.0;                              ///< [m] r of the circle the grid/line/wedge centre flies, >= 0
  GraphKind graph = GraphKind::kDirectedRing;
  int k = 2;                                        ///< k-nearest: in-neighbours per UAV, 1..N-1
  int degree = 2;                                   ///< random: in-degree of every UAV, 1..N-1
  bool pin_all = true;                              ///< b_i = 1 for every UAV (the paper), else b_1 = 1 only
  AirframeKind airframes = AirframeKind::kBase;
  /// The base scenario's airframes (Table 2 for config/paper.yaml), repeated cyclically; at least one.
  std::vector<AirframeParams> base_airframes;
  double airframe_spread = 0.05;                    ///< relative, [0, 0.5): each value in row*(1 +- spread)
  double initial_spread = 2.0;                      ///< [m] initial xy within this of x^d_i(0), >= 0
  double min_separation = 0.5;                      ///< [m] between any two initial positions, >= 0
  std::uint64_t seed = 1;
  /// [m/s] of the references along the circle (w = speed / r), >= 0; unset: the base's r w.
  std::optional<double> speed;
  // From the base scenario:
  double base_radius = 3.0;                         ///< its reference.radius r [m]
  double base_omega = 0.08;                         ///< its reference.omega w [rad/s]
  double tau_u = 0.19;                              ///< its virtual_agent.tau_u, Eq (18) [m/s^2]
  bool base_identity_activation = true;             ///< its observer.activation is the identity
  double phi_max = 14.0;                            ///< its observer.phi_max
};

/// The largest share of Eq (18)'s tau_u that the reference acceleration r w^2 may take.  Measured with
/// 100 UAVs on a 47.8 m circle (docs/tools.md): the formation error is below 0.01 m from 19 s at a share
/// of 0.006 (the paper's speed), 62 s at 0.2, 71 s at 0.25, 85 s at 0.31 and 102 s at 0.4; at 0.5 it is
/// 3.5 m at 120 s, and at 0.78 1,400 m: the virtual agents cannot follow.
inline constexpr double kMaxReferenceAccelShare = 0.25;

/// The reference of every UAV (Eq 46 + d_i): r, dphi and the offsets.
struct FormationLayout {
  double radius = 3.0;              ///< r [m]
  double omega = 0.08;              ///< w [rad/s]
  double phase_step_deg = 60.0;     ///< dphi [deg]
  std::vector<Vec3> offsets;        ///< d_i [m], N of them
  /// x^d_i(0) [m] for each UAV: [r cos((i-1) dphi), r sin((i-1) dphi), 0] + d_i (z0 left out).
  std::vector<Vec3> reference_at_start() const;
};

/// Independent random streams per part (formation, graph, airframes, positions), so that changing
/// one choice does not change another's draws.  splitmix64 of seed and part.
std::mt19937_64 stream(std::uint64_t seed, std::uint64_t part);
/// Uniform in [0, 1) from 53 bits of one draw; uniform integer in [0, n) by rejection.
double uniform01(std::mt19937_64& rng);
int uniform_int(std::mt19937_64& rng, int n);

/// Throws GeneratorError (--uavs, --spacing, --radius, --min-separation, --speed) for a layout that cannot
/// be, or whose reference acceleration r w^2 exceeds kMaxReferenceAccelShare tau_u.
FormationLayout make_formation(const GeneratorParams& p);

/// a_ij = 1 iff UAV i receives from UAV j.  `positions`: where k-nearest measures distance (the references
/// at the start).  Throws GeneratorError (--k, --degree) when no such graph exists for the parameters.
Eigen::MatrixXd make_adjacency(const GeneratorParams& p, const std::vector<Vec3>& positions);

/// The adjacency and pinning as a FormationGraph, whose constructor checks strong connectivity and
/// Lemma 1 (P, Q > 0); its refusal becomes a GeneratorError naming the option that chose the graph.
FormationGraph make_graph(const GeneratorParams& p, const std::vector<Vec3>& positions);

/// N airframes: Table 2's rows cyclically (UAV 7 is row 1), or each value drawn uniformly within
/// +-airframe_spread of that row's, rounded to 4 significant digits.
std::vector<AirframeParams> make_airframes(const GeneratorParams& p);

/// Initial positions at z = 0, each within initial_spread of its reference's xy at the start, rounded
/// to mm, every two at least min_separation apart.  Throws GeneratorError (--min-separation) when a
/// UAV cannot be placed.
std::vector<Vec3> make_initial_positions(const GeneratorParams& p, const std::vector<Vec3>& references);

struct GeneratedScenario {
  GeneratorParams params;
  FormationLayout layout;
  Eigen::MatrixXd adjacency;
  Eigen::VectorXd pinning;
  double lemma1_q_min_eigenvalue = 0.0;
  std::vector<AirframeParams> airframes;
  std::vector<Vec3> initial_positions;
};

/// All of the above, in order.  Throws GeneratorError.
GeneratedScenario generate(const GeneratorParams& p);

struct YamlHeader {
  std::string command_line;  ///< as typed, for the header comment
  std::string name;          ///< the scenario's name:
  std::string extends;       ///< the base file, relative to the written file
};

/// The scenario as a YAML file that extends `header.extends` and replaces its name, description,
/// graph, reference radius and phase step, and uavs.
std::string to_yaml(const GeneratedScenario& g, const YamlHeader& header);

const char* formation_name(FormationKind k);
const char* graph_name(GraphKind k);
const char* airframe_name(AirframeKind k);

}  // namespace hfc::tools
