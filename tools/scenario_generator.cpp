#include "tools/scenario_generator.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <sstream>
#include <utility>

namespace hfc::tools {
namespace {

constexpr int kMaxUavs = 1000;           // the loader's default limits.max_uavs
constexpr int kPlacementAttempts = 1000;  // draws per UAV before make_initial_positions gives up

std::string num(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v + 0.0);  // + 0.0: no "-0"
  return std::string(buf, res.ptr);
}

std::string vec(const Vec3& v) {
  std::string s = "[";  // appended, not "[" + ...: GCC 12's -Wrestrict misfires on operator+(const char*, string&&)
  s += num(v(0));
  s += ", ";
  s += num(v(1));
  s += ", ";
  s += num(v(2));
  s += "]";
  return s;
}

// v rounded to 1/per_unit (per_unit = 1000: mm), as the double nearest that decimal, so it prints short.
double round_to(double v, double per_unit) { return std::round(v * per_unit) / per_unit; }

double round_significant(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return std::strtod(buf, nullptr);
}

std::string sig(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

double min_pairwise_distance(const std::vector<Vec3>& p) {
  double d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = i + 1; j < p.size(); ++j) d = std::min(d, (p[i] - p[j]).norm());
  return d;
}

// Parts of the seed (stream()).
enum Part : std::uint64_t { kGraphPart = 1, kAirframePart = 2, kPositionPart = 3 };

}  // namespace

const char* formation_name(FormationKind k) {
  switch (k) {
    case FormationKind::kCircle: return "circle";
    case FormationKind::kGrid: return "grid";
    case FormationKind::kLine: return "line";
    case FormationKind::kWedge: return "wedge";
  }
  return "?";
}

const char* graph_name(GraphKind k) {
  switch (k) {
    case GraphKind::kDirectedRing: return "directed-ring";
    case GraphKind::kBidirectionalRing: return "bidirectional-ring";
    case GraphKind::kNearest: return "knn";
    case GraphKind::kRandom: return "random";
  }
  return "?";
}

const char* airframe_name(AirframeKind k) { return k == AirframeKind::kBase ? "base" : "spread"; }

std::mt19937_64 stream(std::uint64_t seed, std::uint64_t part) {
  // splitmix64 (Steele, Lea & Flood 2014) of seed + part * golden gamma.
  std::uint64_t z = seed + (part + 1) * 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return std::mt19937_64(z ^ (z >> 31));
}

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

int uniform_int(std::mt19937_64& rng, int n) {
  const std::uint64_t un = static_cast<std::uint64_t>(n);
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % un;
  std::uint64_t x;
  do x = rng();
  while (x >= limit);
  return static_cast<int>(x % un);
}

std::vector<Vec3> FormationLayout::reference_at_start() const {
  std::vector<Vec3> out;
  const double step = phase_step_deg * M_PI / 180.0;
  for (size_t i = 0; i < offsets.size(); ++i) {
    const double a = static_cast<double>(i) * step;
    out.push_back(Vec3(radius * std::cos(a), radius * std::sin(a), 0.0) + offsets[i]);
  }
  return out;
}

FormationLayout make_formation(const GeneratorParams& p) {
  const int n = p.uavs;
  if (n < 2 || n > kMaxUavs)
    throw GeneratorError("--uavs", "must be 2.." + std::to_string(kMaxUavs) + " (limits.max_uavs), got " + std::to_string(n));
  if (!(p.spacing > 0.0) || !std::isfinite(p.spacing))
    throw GeneratorError("--spacing", "must be > 0 m, got " + num(p.spacing));
  if (!(p.radius >= 0.0) || !std::isfinite(p.radius))
    throw GeneratorError("--radius", "must be >= 0 m, got " + num(p.radius));
  FormationLayout f;
  f.offsets.assign(static_cast<size_t>(n), Vec3::Zero());
  if (p.formation == FormationKind::kCircle) {
    // Neighbours on the circle are a chord apart: 2 r sin(dphi / 2) = spacing.
    f.phase_step_deg = 360.0 / n;
    f.radius = p.spacing / (2.0 * std::sin(M_PI / n));
  } else {
    f.phase_step_deg = 0.0;
    f.radius = p.radius;
    const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
    const double c45 = std::sqrt(0.5);
    for (int i = 0; i < n; ++i) {
      Vec3& d = f.offsets[static_cast<size_t>(i)];
      switch (p.formation) {
        case FormationKind::kGrid: d = Vec3((i % cols) * p.spacing, (i / cols) * p.spacing, 0.0); break;
        case FormationKind::kLine: d = Vec3(0.0, i * p.spacing, 0.0); break;
        case FormationKind::kWedge: {
          // UAV 1 at the apex, then left and right arms alternately, one spacing further back each.
          const int rank = (i + 1) / 2;
          const double side = i % 2 == 1 ? 1.0 : -1.0;
          d = Vec3(-rank * p.spacing * c45, side * rank * p.spacing * c45, 0.0);
          break;
        }
        case FormationKind::kCircle: break;
      }
    }
    Vec3 mean = Vec3::Zero();
    for (const auto& d : f.offsets) mean += d;
    mean /= n;
    for (auto& d : f.offsets)
      for (int a = 0; a < 3; ++a) d(a) = round_to(d(a) - mean(a), 1e6);  // µm: readable, exact enough
  }
  const double closest = min_pairwise_distance(f.reference_at_start());
  if (p.min_separation > closest + 1e-9)  // 1 nm: spacing = min_separation is allowed despite cos and sin
    throw GeneratorError("--spacing", "the " + std::string(formation_name(p.formation)) + " formation puts two references " +
                                          sig(closest, 6) + " m apart, under --min-separation " +
                                          num(p.min_separation) + " m; raise --spacing");

  // The speed along the circle, and Eq (18)'s room for it (the header's first limit).
  const double base_speed = std::abs(p.base_radius * p.base_omega);
  const double speed = p.speed.value_or(base_speed);
  if (!(speed >= 0.0) || !std::isfinite(speed))
    throw GeneratorError("--speed", "must be >= 0 m/s, got " + num(speed));
  const double direction = p.base_omega < 0.0 ? -1.0 : 1.0;
  if (f.radius > 0.0) {
    f.omega = direction * speed / f.radius;
  } else {
    if (p.speed && speed > 0.0)
      throw GeneratorError("--speed", "the formation's centre does not move on a circle of --radius 0");
    f.omega = p.base_omega;
  }
  const double accel = f.radius * f.omega * f.omega;
  const double limit = kMaxReferenceAccelShare * p.tau_u;
  if (accel > limit) {
    const double max_speed = std::sqrt(limit * f.radius);
    throw GeneratorError("--speed", "references at " + sig(speed, 4) + " m/s on a circle of r = " + sig(f.radius, 4) +
                                        " m accelerate at r w^2 = " + sig(accel, 4) + " m/s^2, more than " +
                                        num(kMaxReferenceAccelShare) + " of the virtual agent's tau_u = " +
                                        num(p.tau_u) + " m/s^2 (Eq 18); at most " + sig(max_speed, 4) + " m/s");
  }
  return f;
}

Eigen::MatrixXd make_adjacency(const GeneratorParams& p, const std::vector<Vec3>& positions) {
  const int n = static_cast<int>(positions.size());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  switch (p.graph) {
    case GraphKind::kDirectedRing:
      for (int i = 0; i < n; ++i) a(i, (i + n - 1) % n) = 1.0;  // UAV i hears UAV i-1 (the paper's default)
      break;
    case GraphKind::kBidirectionalRing:
      for (int i = 0; i < n; ++i) {
        a(i, (i + n - 1) % n) = 1.0;
        a(i, (i + 1) % n) = 1.0;
      }
      break;
    case GraphKind::kNearest: {
      if (p.k < 1 || p.k >= n)
        throw GeneratorError("--k", std::to_string(p.k) + " nearest neighbours need 1 <= k <= N-1 = " + std::to_string(n - 1) +
                                        " (N = " + std::to_string(n) + " UAVs)");
      for (int i = 0; i < n; ++i) {
        // Distances in nm, so that equal distances (a circle's two neighbours) tie exactly and the
        // lower index wins, whatever the last bits of cos and sin.
        std::vector<std::pair<long long, int>> by_distance;
        for (int j = 0; j < n; ++j)
          if (j != i) by_distance.emplace_back(std::llround((positions[static_cast<size_t>(i)] - positions[static_cast<size_t>(j)]).norm() * 1e9), j);
        std::sort(by_distance.begin(), by_distance.end());
        for (int m = 0; m < p.k; ++m) a(i, by_distance[static_cast<size_t>(m)].second) = 1.0;
      }
      break;
    }
    case GraphKind::kRandom: {
      if (p.degree < 1 || p.degree >= n)
        throw GeneratorError("--degree", "in-degree " + std::to_string(p.degree) + " needs 1 <= degree <= N-1 = " +
                                             std::to_string(n - 1) + " (N = " + std::to_string(n) + " UAVs)");
      auto rng = stream(p.seed, kGraphPart);
      // A directed ring through a random permutation makes it strongly connected; then degree - 1
      // more in-neighbours per UAV, uniformly among the others.
      std::vector<int> order(static_cast<size_t>(n));
      std::iota(order.begin(), order.end(), 0);
      for (int m = n - 1; m > 0; --m) std::swap(order[static_cast<size_t>(m)], order[static_cast<size_t>(uniform_int(rng, m + 1))]);
      for (int m = 0; m < n; ++m) a(order[static_cast<size_t>(m)], order[static_cast<size_t>((m + n - 1) % n)]) = 1.0;
      for (int i = 0; i < n; ++i) {
        std::vector<int> free;
        for (int j = 0; j < n; ++j)
          if (j != i && a(i, j) == 0.0) free.push_back(j);
        for (int m = 0; m < p.degree - 1; ++m) {
          const int pick = m + uniform_int(rng, static_cast<int>(free.size()) - m);
          std::swap(free[static_cast<size_t>(m)], free[static_cast<size_t>(pick)]);
          a(i, free[static_cast<size_t>(m)]) = 1.0;
        }
      }
      break;
    }
  }
  return a;
}

FormationGraph make_graph(const GeneratorParams& p, const std::vector<Vec3>& positions) {
  Eigen::MatrixXd a = make_adjacency(p, positions);
  const int n = static_cast<int>(a.rows());
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  if (p.pin_all)
    b.setOnes();
  else
    b(0) = 1.0;
  try {
    return FormationGraph(std::move(a), std::move(b));
  } catch (const std::invalid_argument& e) {
    const char* option = p.graph == GraphKind::kNearest ? "--k" : p.graph == GraphKind::kRandom ? "--degree" : "--graph";
    std::string what = graph_name(p.graph);
    if (p.graph == GraphKind::kNearest) what = std::to_string(p.k) + "-nearest-neighbour graph of this " + formation_name(p.formation);
    throw GeneratorError(option, "the " + what + " fails Lemma 1 (no such graph for these parameters): " + e.what());
  }
}

std::vector<AirframeParams> make_airframes(const GeneratorParams& p) {
  if (!(p.airframe_spread >= 0.0 && p.airframe_spread < 0.5))
    throw GeneratorError("--airframe-spread", "must be in [0, 0.5), got " + num(p.airframe_spread));
  if (p.base_airframes.empty()) throw GeneratorError("--base", "the base scenario has no uavs to take airframes from");
  auto rng = stream(p.seed, kAirframePart);
  std::vector<AirframeParams> out;
  for (int i = 0; i < p.uavs; ++i) {
    AirframeParams a = p.base_airframes[static_cast<size_t>(i) % p.base_airframes.size()];
    if (p.airframes == AirframeKind::kSpread) {
      auto draw = [&](double& v) { v = round_significant(v * (1.0 + p.airframe_spread * (2.0 * uniform01(rng) - 1.0)), 4); };
      draw(a.mass);
      draw(a.arm_length);
      for (int k = 0; k < 3; ++k) draw(a.inertia(k));
      draw(a.drag);
      draw(a.yaw_coefficient);
    }
    out.push_back(a);
  }
  return out;
}

std::vector<Vec3> make_initial_positions(const GeneratorParams& p, const std::vector<Vec3>& references) {
  if (!(p.initial_spread >= 0.0) || !std::isfinite(p.initial_spread))
    throw GeneratorError("--initial-spread", "must be >= 0 m, got " + num(p.initial_spread));
  if (!(p.min_separation >= 0.0) || !std::isfinite(p.min_separation))
    throw GeneratorError("--min-separation", "must be >= 0 m, got " + num(p.min_separation));
  auto rng = stream(p.seed, kPositionPart);
  const double s = p.initial_spread;
  std::vector<Vec3> out;
  for (size_t i = 0; i < references.size(); ++i) {
    bool placed = false;
    for (int attempt = 0; attempt < kPlacementAttempts && !placed; ++attempt) {
      // Uniform in the disc of radius s around the reference's xy (rejection from the square).
      double dx = 0.0, dy = 0.0;
      if (s > 0.0) {
        do {
          dx = 2.0 * uniform01(rng) - 1.0;
          dy = 2.0 * uniform01(rng) - 1.0;
        } while (dx * dx + dy * dy > 1.0);
      }
      const Vec3 c(round_to(references[i](0) + s * dx, 1e3), round_to(references[i](1) + s * dy, 1e3), 0.0);
      placed = std::all_of(out.begin(), out.end(), [&](const Vec3& q) { return (q - c).norm() >= p.min_separation; });
      if (placed) out.push_back(c);
      if (s == 0.0) break;  // one candidate only
    }
    if (!placed)
      throw GeneratorError("--min-separation", "cannot place UAV " + std::to_string(i + 1) + " at least " + num(p.min_separation) +
                                                   " m from the others within --initial-spread " + num(s) + " m of its reference (" +
                                                   std::to_string(s > 0.0 ? kPlacementAttempts : 1) +
                                                   " draws); lower --min-separation or raise --initial-spread or --spacing");
  }
  return out;
}

GeneratedScenario generate(const GeneratorParams& p) {
  GeneratedScenario g;
  g.params = p;
  g.layout = make_formation(p);
  const std::vector<Vec3> refs = g.layout.reference_at_start();
  const FormationGraph graph = make_graph(p, refs);
  g.adjacency = graph.adjacency();
  g.pinning = graph.pinning();
  g.lemma1_q_min_eigenvalue = graph.lemma1_Q_min_eigenvalue();
  g.airframes = make_airframes(p);
  g.initial_positions = make_initial_positions(p, refs);
  return g;
}

std::string to_yaml(const GeneratedScenario& g, const YamlHeader& h) {
  const GeneratorParams& p = g.params;
  const int n = p.uavs;
  std::string graph = graph_name(p.graph);
  if (p.graph == GraphKind::kNearest) graph += " (k = " + std::to_string(p.k) + ")";
  if (p.graph == GraphKind::kRandom) graph += " (in-degree " + std::to_string(p.degree) + ")";
  std::string formation = std::string(formation_name(p.formation)) + ", spacing " + num(p.spacing) + " m";
  std::string airframes = p.airframes == AirframeKind::kBase ? "the base's airframes cyclically"
                                                             : "the base's airframes cyclically +-" + num(p.airframe_spread * 100.0) + " %";
  std::ostringstream o;
  o << "# Generated by hfc_scenario, seed " << p.seed << ", with the command line\n"
    << "#   " << h.command_line << "\n"
    << "# " << n << " UAVs; formation " << formation << " (r = " << sig(g.layout.radius, 6) << " m, dphi = "
    << sig(g.layout.phase_step_deg, 6) << " deg";
  if (p.formation != FormationKind::kCircle) o << ", offsets d_i";
  o << ");\n# graph " << graph << ", " << (p.pin_all ? "b_i = 1 for every UAV" : "b_1 = 1 only")
    << "; Lemma 1 holds (strongly connected, P > 0, min eigenvalue of Q = " << sig(g.lemma1_q_min_eigenvalue, 6) << ");\n"
    << "# airframes " << airframes << "; initial positions within " << num(p.initial_spread) << " m of x^d_i(0), >= "
    << num(p.min_separation) << " m apart.\n"
    << "# Every key not written here comes from the base file (extends:, relative to this file).\n"
    << "schema: 1\n"
    << "extends: " << h.extends << "\n"
    << "name: " << h.name << "\n"
    << "description: " << n << " UAVs, " << formation << ", graph " << graph << ", airframes " << airframes << ", seed "
    << p.seed << " (hfc_scenario)\n\n";
  o << "# a_ij = 1 iff UAV i receives from UAV j.\ngraph:\n  adjacency:\n";
  for (int i = 0; i < n; ++i) {
    o << "    - [";
    for (int j = 0; j < n; ++j) o << (j ? ", " : "") << num(g.adjacency(i, j));
    o << "]\n";
  }
  o << "  pinning: [";
  for (int i = 0; i < n; ++i) o << (i ? ", " : "") << num(g.pinning(i));
  o << "]\n\n";
  const double speed = std::abs(g.layout.radius * g.layout.omega);
  o << "# Eq (46) + formation_offset d_i, at " << sig(speed, 6) << " m/s along the circle (r w^2 = "
    << sig(g.layout.radius * g.layout.omega * g.layout.omega, 4) << " m/s^2, at most " << num(kMaxReferenceAccelShare)
    << " tau_u); z0, climb_rate and yaw from the base.\n"
    << "reference:\n  radius: " << num(g.layout.radius) << "\n  omega: " << num(g.layout.omega)
    << "\n  phase_step_deg: " << num(g.layout.phase_step_deg) << "\n\n";
  if (p.base_identity_activation) {
    o << "# The identity activation's adaptation mode rises with ||[x; v]|| (docs/deviations.md, item 6); norm_capped\n"
      << "# equals it while ||[x; v]|| <= phi_max and bounds it beyond.\n"
      << "observer:\n  activation: norm_capped\n  phi_max: " << num(p.phi_max) << "\n\n";
  }
  o << "uavs:\n";
  for (int i = 0; i < n; ++i) {
    const AirframeParams& a = g.airframes[static_cast<size_t>(i)];
    o << "  - {id: " << i + 1 << ", mass: " << num(a.mass) << ", arm_length: " << num(a.arm_length) << ", inertia: "
      << vec(a.inertia) << ", drag: " << num(a.drag) << ", yaw_coefficient: " << num(a.yaw_coefficient)
      << ", initial_position: " << vec(g.initial_positions[static_cast<size_t>(i)]);
    if (p.formation != FormationKind::kCircle) o << ", formation_offset: " << vec(g.layout.offsets[static_cast<size_t>(i)]);
    o << "}\n";
  }
  return o.str();
}

}  // namespace hfc::tools
