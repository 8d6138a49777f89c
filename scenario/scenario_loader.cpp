#include "scenario/scenario_loader.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/discovery_servers.hpp"
#include "scenario/yaml_reader.hpp"

namespace hfc {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

bool is_multiple(double value, double step) {
  const double r = value / step;
  return std::abs(r - std::round(r)) < 1e-6 && std::round(r) >= 1.0;
}

void read_simulation(YamlMap m, Scenario& s, double& record_every) {
  m.read("t_step", s.t_step, true, positive());
  m.read("duration", s.duration, true, positive());
  m.read_enum("variant", s.variant, {{"tsc", agents::Variant::kTsc}, {"toc", agents::Variant::kToc}});
  m.read("plant_substeps", s.plant_substeps, false, int_at_least(1));
  m.read("record_every", record_every, false, positive());
  m.read("bound_window", s.bound_window, false, positive());
  m.finish();
}

void read_airframe(YamlMap& m, AirframeParams& a) {
  m.read("mass", a.mass, true, positive());
  m.read("arm_length", a.arm_length, true, positive());
  m.read<3>("inertia", a.inertia, true, positive());
  m.read("drag", a.drag, true, non_negative());
  m.read("yaw_coefficient", a.yaw_coefficient, true, positive());
}

void read_virtual_agent(YamlMap m, agents::VirtualAgent::Params& p) {
  m.read("u_max", p.u_max, true, positive());
  m.read("tau_e", p.tau_e, true, positive());
  m.read("psi_e", p.psi_e, true, positive());
  m.read("c", p.c, true, positive());
  m.read("lambda", p.lambda, true, positive());
  m.read("k", p.k, true, positive());
  m.read("tau_u", p.tau_u, true, positive());
  m.read("psi_u", p.psi_u, true, positive());
  m.finish();
}

void read_observer(YamlMap m, agents::NeuralObserver::Params& p) {
  using O = agents::NeuralObserver;
  m.read("lambda", p.lambda, true, positive());
  m.read("c", p.c, true, positive());
  m.read("k", p.k, true, positive());
  m.read("eta1", p.eta1, true, positive());
  m.read("eta2", p.eta2, true, non_negative());
  m.read_enum("discretisation", p.discretisation,
              {{"forward_euler", O::Discretisation::kForwardEuler},
               {"held_rk4", O::Discretisation::kHeldRk4},
               {"extrapolated_rk4", O::Discretisation::kExtrapolatedRk4},
               {"semi_implicit", O::Discretisation::kSemiImplicit},
               {"predicted_rk4", O::Discretisation::kPredictedRk4}});
  m.read_enum("activation", p.activation,
              {{"identity", O::Activation::kIdentity}, {"norm_capped", O::Activation::kNormCapped}});
  m.read("phi_max", p.phi_max, false, positive());
  m.finish();
}

// One entry of a link's faults, read once; apply() sets only the keys the entry names, so that
// later entries refine earlier ones ("all" first, then one edge).  `edge` allows delay_steps.
struct FaultEntry {
  FaultSpec value;
  bool drop = false, p_good_bad = false, p_bad_good = false, delay = false, blackouts = false;

  void apply(FaultSpec& f) const {
    if (drop) f.drop = value.drop;
    if (p_good_bad) f.p_good_bad = value.p_good_bad;
    if (p_bad_good) f.p_bad_good = value.p_bad_good;
    if (delay) f.delay_steps = value.delay_steps;
    if (blackouts) f.blackouts = value.blackouts;
  }
};

FaultEntry read_fault_entry(YamlMap& m, bool edge) {
  FaultEntry e;
  e.drop = m.has("drop");
  m.read("drop", e.value.drop, false, in_range(0.0, 1.0));
  e.p_good_bad = m.has("p_good_bad");
  m.read("p_good_bad", e.value.p_good_bad, false, in_range(0.0, 1.0));
  e.p_bad_good = m.has("p_bad_good");
  m.read("p_bad_good", e.value.p_bad_good, false, [](const double& v) -> std::optional<std::string> {
    if (v > 0.0 && v <= 1.0) return std::nullopt;
    return "must be in (0, 1]";
  });
  if (edge) {
    e.delay = m.has("delay_steps");
    int delay = 0;
    m.read("delay_steps", delay, false, int_at_least(0));
    e.value.delay_steps = delay;
  }
  e.blackouts = m.has("blackouts");
  Eigen::MatrixXd w;
  if (m.read_matrix("blackouts", w, -1, 2, false)) {
    for (Eigen::Index r = 0; r < w.rows(); ++r) {
      if (!(w(r, 0) < w(r, 1)) || w(r, 0) < 0.0)
        m.report("blackouts", "window " + std::to_string(r) + " must be [t0, t1) with 0 <= t0 < t1");
      e.value.blackouts.emplace_back(w(r, 0), w(r, 1));
    }
  }
  return e;
}

void read_faults(YamlMap m, Scenario& s) {
  FaultsConfig& f = s.faults;
  std::int64_t seed = static_cast<std::int64_t>(f.seed);
  m.read("seed", seed);
  if (seed < 0) m.report("seed", "must be >= 0, got " + std::to_string(seed));
  f.seed = static_cast<std::uint64_t>(seed);
  m.read("stale_after", f.stale_after, false, positive());
  m.read("command_timeout", f.command_timeout, false, positive());
  m.read("resync_after", f.resync_after, false, positive());
  m.read_enum("failsafe", f.failsafe, {{"hover", Failsafe::kHover}, {"level", Failsafe::kLevel}, {"cut", Failsafe::kCutMotors}});
  m.read("max_motor_force", f.max_motor_force, false, positive());
  const int n = s.size();
  for (YamlMap e : m.list("edges")) {
    std::string which;
    e.read("edge", which, true);
    std::vector<std::pair<int, int>> targets;
    if (which == "all") {
      for (int i = 0; s.graph && i < n; ++i)
        for (const InNeighbour& nb : s.graph->in_neighbours(i)) targets.emplace_back(nb.index + 1, i + 1);
    } else if (which.size() > 3 && (which.starts_with("*->") || which.ends_with("->*"))) {
      const bool into = which.starts_with("*->");  // "*->i": every edge into i; "j->*": every edge out of j
      int id = 0;
      try {
        size_t used = 0;
        id = std::stoi(into ? which.substr(3) : which.substr(0, which.size() - 3), &used);
        if (used != which.size() - 3) id = 0;
      } catch (const std::exception&) {
        id = 0;
      }
      if (id < 1 || id > n) {
        e.report("edge", "'" + which + "' must name a UAV id in 1.." + std::to_string(n));
      } else {
        for (int i = 0; s.graph && i < n; ++i)
          for (const InNeighbour& nb : s.graph->in_neighbours(i))
            if ((into && i + 1 == id) || (!into && nb.index + 1 == id)) targets.emplace_back(nb.index + 1, i + 1);
      }
    } else if (!which.empty()) {
      int from = 0, to = 0;
      char arrow[3] = {};
      int used = 0;
      if (std::sscanf(which.c_str(), "%d%2[->]%d%n", &from, arrow, &to, &used) != 3 || std::string(arrow) != "->" ||
          used != static_cast<int>(which.size())) {
        e.report("edge", "must be \"all\", \"j->i\" (UAV i receives from UAV j), \"*->i\" or \"j->*\", got '" + which + "'");
      } else if (from < 1 || from > n || to < 1 || to > n || !s.graph || !(s.graph->adjacency()(to - 1, from - 1) > 0.0)) {
        e.report("edge", "'" + which + "' is not an edge of the graph (a_" + std::to_string(to) + std::to_string(from) +
                             " must be > 0)");
      } else {
        targets.emplace_back(from, to);
      }
    }
    const FaultEntry entry = read_fault_entry(e, true);
    for (const auto& t : targets) entry.apply(f.edges[t]);
    e.finish();
  }
  for (YamlMap u : m.list("uavs")) {
    std::string which;
    u.read("uav", which, true);
    std::vector<int> ids;
    if (which == "all") {
      for (int i = 1; i <= n; ++i) ids.push_back(i);
    } else if (!which.empty()) {
      try {
        size_t used = 0;
        const int id = std::stoi(which, &used);
        if (used != which.size() || id < 1 || id > n) throw std::out_of_range(which);
        ids.push_back(id);
      } catch (const std::exception&) {
        u.report("uav", "must be \"all\" or a UAV id in 1.." + std::to_string(n) + ", got '" + which + "'");
      }
    }
    for (const char* link : {"command", "state"}) {
      if (!u.has(link)) continue;
      YamlMap l = u.map(link);
      const FaultEntry entry = read_fault_entry(l, false);
      for (int id : ids) entry.apply((std::string(link) == "command" ? f.command_links : f.state_links)[id]);
      l.finish();
    }
    u.finish();
  }
  m.finish();
}

template <typename P>
void read_loop(YamlMap m, P& p) {
  m.read("lambda", p.lambda, true, positive());
  m.read("c", p.c, true, positive());
  m.read("k", p.k, true, positive());
  m.finish();
}

// The text of a configuration file, refusing what is not a regular file of a sane size before
// reading it (a directory, /dev/zero, a FIFO).  `who` prefixes messages ("x.yaml:extends").
std::string read_config_file(const std::string& path, const std::string& who) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st))
    throw ConfigError({who + ": cannot open the file " + (who == path ? std::string() : path + " ") +
                       "(" + (ec ? ec.message() : std::string("no such file")) + ")"});
  const std::string name = who == path ? std::string() : path + " ";
  if (fs::is_directory(st)) throw ConfigError({who + ": " + name + "is a directory, not a file"});
  if (!fs::is_regular_file(st)) throw ConfigError({who + ": " + name + "is not a regular file"});
  const auto size = fs::file_size(path, ec);
  if (!ec && size > kMaxConfigFileBytes)
    throw ConfigError({who + ": " + name + "is " + std::to_string(size) + " bytes; configuration files are limited to " +
                       std::to_string(kMaxConfigFileBytes >> 20) + " MiB"});
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError({who + ": cannot open the file " + (who == path ? std::string() : path)});
  std::string text;
  text.resize(static_cast<size_t>(size));
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<size_t>(in.gcount()));
  if (in.bad()) throw ConfigError({who + ": reading " + path + " failed"});
  return text;
}

std::string canonical(const std::string& path) {
  std::error_code ec;
  const auto c = std::filesystem::weakly_canonical(path, ec);
  return ec ? std::filesystem::absolute(path).lexically_normal().string() : c.string();
}

// Parses one file and, when it says `extends: BASE` (a path relative to it), merges it over BASE.
// `chain` holds the canonical path of every file read so far (a cycle is a repeat, symlinks
// resolved); every key problem of every file (duplicates, non-scalar keys) goes to `problems`.
YAML::Node load_with_bases(const std::string& yaml_text, const std::string& source, ConfigProblems& problems,
                           std::vector<std::string>& chain) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    ConfigProblems p(source);
    p.add("(yaml)", std::string("not valid YAML: ") + e.msg, e.mark.line);
    throw ConfigError(p.messages());
  }
  if (!root || root.IsNull()) throw ConfigError({source + ":(top level): file is empty"});
  {
    ConfigProblems keys(source);
    const bool walkable = check_keys(root, "", keys);
    if (!walkable) throw ConfigError(keys.messages());  // merging it would not end
    for (const auto& m : keys.messages()) problems.add_formatted(m);
  }
  // A relative dds.profiles is relative to the file that says it, whichever file extends it.
  for (const char* key : {"profiles", "security"})
    if (root.IsMap() && root["dds"] && root["dds"].IsMap() && root["dds"][key] && root["dds"][key].IsScalar() &&
        !root["dds"][key].Scalar().empty()) {
      const std::filesystem::path p(root["dds"][key].Scalar());
      if (p.is_relative())
        root["dds"][key] =
            std::filesystem::absolute(std::filesystem::path(source).parent_path() / p).lexically_normal().string();
    }
  if (!root.IsMap() || !root["extends"]) return root;
  const YAML::Node ext = root["extends"];
  if (!ext.IsScalar() || ext.Scalar().empty()) throw ConfigError({source + ":extends: must be a file name"});
  const std::filesystem::path base_path = std::filesystem::path(source).parent_path() / ext.Scalar();
  const std::string base = base_path.lexically_normal().string();
  const std::string base_real = canonical(base);
  for (const auto& seen : chain)
    if (seen == base_real) throw ConfigError({source + ":extends: cycle through " + base});
  const std::string text = read_config_file(base, source + ":extends");
  chain.push_back(base_real);
  const YAML::Node base_root = load_with_bases(text, base, problems, chain);
  root.remove("extends");
  problems.omit_lines();
  return merge_yaml(base_root, root);
}

std::string number_text(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

// The command-line overrides as (flag, key path, YAML text), in the order they apply.
std::vector<SetOverride> override_list(const ScenarioOverrides& o, ConfigProblems& problems) {
  std::vector<SetOverride> out = o.sets;
  auto number = [&](const std::optional<double>& v, const char* flag, const char* path) {
    if (!v) return;
    if (!std::isfinite(*v)) {
      problems.add_formatted(std::string(flag) + ": must be a finite number, got " + number_text(*v));
      return;
    }
    out.push_back({flag, path, number_text(*v)});
  };
  if (o.variant) out.push_back({"--variant", "simulation.variant", variant_name(*o.variant)});
  number(o.duration, "--duration", "simulation.duration");
  number(o.t_step, "--t-step", "simulation.t_step");
  if (o.domain) out.push_back({"--domain", "dds.domain", std::to_string(*o.domain)});
  if (o.transport) out.push_back({"--transport", "dds.transport", *o.transport});
  if (o.realtime) out.push_back({"--realtime", "dds.realtime", *o.realtime ? "true" : "false"});
  number(o.rate_factor, "--rate-factor", "dds.rate_factor");
  return out;
}

void read_limits(YamlMap m, RunLimits& l) {
  m.read("max_steps", l.max_steps, false, positive());
  m.read("max_plant_substeps", l.max_plant_substeps, false, int_at_least(1));
  m.read("max_uavs", l.max_uavs, false, int_at_least(2));
  m.read("max_csv_mb", l.max_csv_mb, false, positive());
  m.finish();
}

}  // namespace

namespace {

Scenario parse_tree(const std::string& yaml_text, const std::string& source, const ScenarioOverrides& overrides) {
  ConfigProblems problems(source);
  std::vector<std::string> chain{canonical(source)};
  YAML::Node root = load_with_bases(yaml_text, source, problems, chain);
  // Keys that cannot be read unambiguously (duplicates, lists as keys): nothing below is meaningful.
  if (!problems.empty()) throw ConfigError(problems.messages());

  // Command-line overrides go into the tree, so that they are validated like the file, and named.
  std::string override_note;
  for (const SetOverride& o : override_list(overrides, problems)) {
    if (!root.IsMap()) break;
    if (set_path(root, o.path, o.value, o.flag, problems)) {
      problems.label(o.path, o.flag);
      override_note += " " + o.flag + (o.flag.starts_with("--set ") ? "=" : " ") + o.value;
    }
  }

  Scenario s;
  s.source = source;
  YamlMap top(root, "", problems);
  int schema = 1;
  top.read("schema", schema, true);
  if (top.has("schema") && schema != 1) top.report("schema", "unsupported schema " + std::to_string(schema) + ", expected 1");
  top.read("name", s.name, true);
  std::string description;
  top.read("description", description);
  double record_every = 0.01;
  read_simulation(top.map("simulation", true), s, record_every);
  top.read("gravity", s.gravity, false, positive());

  // UAVs (Table 2).
  const auto uav_maps = top.list("uavs", true);
  for (size_t i = 0; i < uav_maps.size(); ++i) {
    YamlMap m = uav_maps[i];
    UavConfig u;
    m.read("id", u.id, true);
    if (m.has("id") && u.id != static_cast<int>(i) + 1)
      m.report("id", "UAV ids must be 1, 2, ... in list order; expected " + std::to_string(i + 1) + ", got " +
                         std::to_string(u.id));
    read_airframe(m, u.airframe);
    m.read<3>("initial_position", u.initial_position, true);
    m.read<3>("formation_offset", u.formation_offset);
    m.finish();
    s.uavs.push_back(u);
  }
  if (top.has("uavs") && s.uavs.size() < 2) top.report("uavs", "needs at least 2 UAVs, got " + std::to_string(s.uavs.size()));
  const int n = static_cast<int>(s.uavs.size());

  // Graph (Section 2.2): a_ij = 1 iff UAV i receives from UAV j.
  {
    YamlMap g = top.map("graph", true);
    Eigen::MatrixXd adjacency;
    Eigen::VectorXd pinning;
    const bool a_ok = g.read_matrix("adjacency", adjacency, n, n, true);
    const bool b_ok = g.read_vector("pinning", pinning, n, true, non_negative());
    g.finish();
    if (a_ok && b_ok && n >= 2) {
      try {
        s.graph.emplace(adjacency, pinning);
      } catch (const std::invalid_argument& e) {
        problems.add("graph", e.what());
      }
    }
  }

  // Reference, Eq (46).
  {
    YamlMap r = top.map("reference", true);
    r.read("radius", s.reference.radius, true, non_negative());
    r.read("omega", s.reference.omega, true);
    double phase_deg = 60.0;
    r.read("phase_step_deg", phase_deg, true);
    s.reference.phase_step = phase_deg * kDegToRad;
    r.read("z0", s.reference.z0, true);
    r.read("climb_rate", s.reference.climb_rate, true);
    r.read("yaw", s.reference.yaw, false, in_range(-M_PI, M_PI));
    r.finish();
  }

  // Disturbances of Section 4.
  {
    YamlMap d = top.map("disturbance", true);
    d.read<6>("amplitude", s.disturbance.amplitude, true, non_negative());
    d.read<6>("omega", s.disturbance.omega, true);
    Vec6 phase_deg = s.disturbance.phase_step / kDegToRad;
    d.read<6>("phase_step_deg", phase_deg, true);
    s.disturbance.phase_step = phase_deg * kDegToRad;
    d.finish();
  }

  read_virtual_agent(top.map("virtual_agent", true), s.virtual_agent);
  read_observer(top.map("observer", true), s.observer);
  read_loop(top.map("position_loop", true), s.position);
  read_loop(top.map("attitude_loop", true), s.attitude);
  {
    YamlMap g = top.map("guidance");
    g.read("min_vertical_accel", s.guidance.min_vertical_accel, false, positive());
    g.read("min_tilt_cosine", s.guidance.min_tilt_cosine, false, in_range(1e-3, 1.0));
    double max_tilt_deg = s.guidance.max_tilt / kDegToRad;
    g.read("max_tilt_deg", max_tilt_deg, false, in_range(0.1, 89.0));
    s.guidance.max_tilt = max_tilt_deg * kDegToRad;
    g.finish();
  }
  {
    YamlMap d = top.map("differentiator", true);
    if (d.has("t_diff"))
      d.report("t_diff", "replaced by differentiator.t_diff_steps: the paper's window is 10 t_step (Section 4), "
                         "which a window in seconds does not keep when simulation.t_step changes");
    d.read("t_diff_steps", s.t_diff_steps, true);
    if (s.t_diff_steps < 1 || s.t_diff_steps > 1000000)
      d.report("t_diff_steps", "must be an integer from 1 to 1000000, got " + std::to_string(s.t_diff_steps));
    d.read("zeta1_max", s.differentiator.zeta1_max, true, positive());
    d.read("zeta2_max", s.differentiator.zeta2_max, true, positive());
    d.read_enum("algorithm1", s.differentiator.tsc_mode,
                {{"intent", agents::SmoothedDifferentiator::Mode::kIntent},
                 {"literal", agents::SmoothedDifferentiator::Mode::kLiteral}});
    d.finish();
  }
  {
    YamlMap f = top.map("introduction", true);
    f.read("gamma1", s.introduction.gamma1, true, positive());
    f.read("gamma2", s.introduction.gamma2, true, positive());
    f.finish();
  }
  {
    YamlMap d = top.map("dds");
    d.read("domain", s.dds.domain, false, [](const int& v) -> std::optional<std::string> {
      if (v >= 0 && v <= 232) return std::nullopt;
      return "must be in [0, 232] (Fast DDS port mapping), got " + std::to_string(v);
    });
    std::string profiles = "dds/hfc_profiles.xml";
    d.read("profiles", profiles);
    const std::filesystem::path pp(profiles);
    s.dds.profiles_file =
        (pp.is_absolute() ? pp : std::filesystem::path(source).parent_path() / pp).lexically_normal().string();
    d.read_enum("transport", s.dds.transport, {{"shm", std::string("shm")}, {"udp", std::string("udp")}});
    d.read("ready_timeout", s.dds.ready_timeout, false, positive());
    d.read("step_timeout", s.dds.step_timeout, false, positive());
    d.read("realtime", s.dds.realtime);
    d.read("rate_factor", s.dds.rate_factor, false, positive());
    d.read("rt_priority", s.dds.rt_priority, false, [](const int& v) -> std::optional<std::string> {
      if (v >= 0 && v <= 99) return std::nullopt;
      return "must be 0 (normal scheduling) or a SCHED_FIFO priority in [1, 99], got " + std::to_string(v);
    });
    d.read("edge_stale_after", s.dds.edge_stale_after, false, positive());
    d.read("edge_lost_after", s.dds.edge_lost_after, false, positive());
    s.dds.rebuild_after = 2.0 * s.dds.step_timeout;
    d.read("rebuild_after", s.dds.rebuild_after, false, positive());
    if (s.dds.rebuild_after < 1.5 * s.dds.step_timeout)
      d.report("rebuild_after", "must be at least 1.5 x dds.step_timeout: the plant may wait one step timeout "
                                "for a dead agent, and its neighbours for it");
    d.read("address", s.dds.address);
    d.read("discovery_server", s.dds.discovery_server);
    d.read("security", s.dds.security);
    if (!s.dds.security.empty() && s.dds.transport != "udp")
      d.report("security", std::string(kSecurityNeedsUdp));
    d.read("batched_lockstep", s.dds.batched_lockstep);
    if (s.dds.batched_lockstep && !s.dds.security.empty()) d.report("batched_lockstep", std::string(kBatchedNeedsNoSecurity));
    if (!s.dds.security.empty() && std::filesystem::path(s.dds.security).is_relative())
      s.dds.security = (std::filesystem::path(source).parent_path() / s.dds.security).lexically_normal().string();
    if (!s.dds.discovery_server.empty()) {
      try {
        parse_discovery_servers(s.dds.discovery_server);
      } catch (const std::invalid_argument& e) {
        d.report("discovery_server", e.what());
      }
    }
    if (s.dds.edge_lost_after <= s.dds.edge_stale_after)
      d.report("edge_lost_after", "must be greater than dds.edge_stale_after");
    d.finish();
  }
  read_limits(top.map("limits"), s.limits);
  read_faults(top.map("faults"), s);
  top.finish();

  for (UavConfig& u : s.uavs) u.airframe.gravity = s.gravity;

  // Cross-field checks.
  if (s.t_step > 0.0) {
    if (!is_multiple(record_every, s.t_step))
      problems.add("simulation.record_every", "must be a positive multiple of simulation.t_step");
    if (!is_multiple(s.duration, s.t_step))
      problems.add("simulation.duration", "must be a positive multiple of simulation.t_step");
    s.record_every_steps = std::max<std::int64_t>(1, std::llround(std::min(record_every / s.t_step, 1e15)));
  }

  // Sizes that cannot finish: refused before anything runs, naming the limit to raise.
  const RunLimits& lim = s.limits;
  const double steps = s.t_step > 0.0 ? s.duration / s.t_step : 0.0;
  bool t_step_from_command_line = false;
  for (const SetOverride& o : overrides.sets) t_step_from_command_line |= o.path == "simulation.t_step";
  t_step_from_command_line |= overrides.t_step.has_value();
  if (steps > lim.max_steps)
    problems.add(t_step_from_command_line ? "simulation.t_step" : "simulation.duration", "is " + number_text(steps) + " control steps (duration / t_step), over limits.max_steps = " +
                                            number_text(lim.max_steps) + "; raise limits.max_steps to run it");
  if (s.plant_substeps > lim.max_plant_substeps)
    problems.add("simulation.plant_substeps", "is over limits.max_plant_substeps = " + std::to_string(lim.max_plant_substeps) +
                                                  "; raise limits.max_plant_substeps to run it");
  if (s.size() > lim.max_uavs)
    problems.add("uavs", std::to_string(s.size()) + " UAVs, over limits.max_uavs = " + std::to_string(lim.max_uavs) +
                             "; raise limits.max_uavs to run them");
  if (steps <= lim.max_steps && s.record_every_steps > 0) {
    // timeseries.csv: 1 + 34 N + 10 columns of about 20 characters each.
    const double rows = std::floor(steps / static_cast<double>(s.record_every_steps)) + 1.0;
    const double mb = rows * (11.0 + 34.0 * s.size()) * 20.0 / 1e6;
    if (mb > lim.max_csv_mb)
      problems.add("simulation.record_every",
                   "timeseries.csv would be about " + number_text(std::round(mb)) + " MB (" + number_text(rows) + " rows of " +
                       std::to_string(11 + 34 * s.size()) + " columns), over limits.max_csv_mb = " +
                       number_text(lim.max_csv_mb) + "; record less often, or raise limits.max_csv_mb");
  }

  if (!problems.empty()) throw ConfigError(problems.messages());

  s.sources = chain;
  s.resolved_yaml = "# resolved from " + source + (override_note.empty() ? "" : "; command line:" + override_note) +
                    "\n" + YAML::Dump(root) + "\n";
  return s;
}

}  // namespace

SetOverride parse_set_argument(const std::string& argument) {
  const auto eq = argument.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError({"--set '" + argument + "': must be key.path=value, for example simulation.duration=20"});
  const std::string path = argument.substr(0, eq);
  return {"--set " + path, path, argument.substr(eq + 1)};
}

Scenario parse_scenario(const std::string& yaml_text, const std::string& source, const ScenarioOverrides& overrides) {
  try {
    return parse_tree(yaml_text, source, overrides);
  } catch (const YAML::Exception& e) {  // anything yaml-cpp throws that the reader did not foresee
    ConfigProblems p(source);
    p.add("(yaml)", e.msg, e.mark.line);
    throw ConfigError(p.messages());
  }
}

std::optional<agents::Variant> parse_variant(const std::string& name) {
  if (name == "tsc") return agents::Variant::kTsc;
  if (name == "toc") return agents::Variant::kToc;
  return std::nullopt;
}


Scenario load_scenario(const std::string& path, const ScenarioOverrides& overrides) {
  return parse_scenario(read_config_file(path, path), path, overrides);
}

}  // namespace hfc
