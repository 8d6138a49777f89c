// hfc_scenario: writes a scenario for N UAVs (formation, graph, airframes, initial positions) as a
// YAML file that extends config/paper.yaml, seeded and repeatable (docs/tools.md).  The file is loaded
// with the strict loader before it is written.
// Exit codes (common/exit_code.hpp): 0 written, 1 I/O error, 2 bad arguments or no such scenario
// ("--flag: message").
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/process_main.hpp"
#include "scenario/scenario_loader.hpp"
#include "tools/scenario_generator.hpp"

namespace {

namespace fs = std::filesystem;
using hfc::tools::AirframeKind;
using hfc::tools::FormationKind;
using hfc::tools::GraphKind;

// argv as a shell would read it back: words with anything but [A-Za-z0-9_./=:,+-] single-quoted.
std::string shell_line(const std::vector<std::string>& argv) {
  std::string out;
  for (const auto& a : argv) {
    bool plain = !a.empty();
    for (char c : a) plain = plain && (std::isalnum(static_cast<unsigned char>(c)) || std::string("_./=:,+-").find(c) != std::string::npos);
    std::string w = a;
    if (!plain) {
      w = "'";
      for (char c : a) w += c == '\'' ? std::string("'\\''") : std::string(1, c);
      w += "'";
    }
    out += (out.empty() ? "" : " ") + w;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hfc_scenario: writes a scenario for N UAVs (formation, graph, airframes, initial positions) that "
               "extends config/paper.yaml, seeded and repeatable; the graph is checked against Lemma 1 and the file "
               "against the strict loader before it is written"};
  hfc::tools::GeneratorParams p;
  std::string formation = "circle", graph = "directed-ring", airframes = "base", pinning = "all";
  std::string out = "-", base = "config/paper.yaml", name;
  std::optional<int> k, degree;
  std::optional<double> radius, airframe_spread, speed;
  bool overwrite = false;
  app.add_option("--uavs,-n", p.uavs, "number of UAVs N, 2..1000")->required();
  app.add_option("--formation", formation,
                 "circle: evenly on the Eq (46) circle (phase step 360/N deg, radius from --spacing); grid, line, wedge: "
                 "formation offsets around one point of the circle of --radius")
      ->check(CLI::IsMember({"circle", "grid", "line", "wedge"}))
      ->capture_default_str();
  app.add_option("--spacing", p.spacing, "[m] between neighbouring references")->capture_default_str();
  app.add_option("--radius", radius, "[m] radius of the circle the centre of a grid, line or wedge flies (default 3, the paper's)");
  app.add_option("--speed", speed,
                 "[m/s] of the references along their circle, w = speed / r (default the base's r w: 0.24, the paper's); "
                 "refused if r w^2 exceeds 1/4 of the virtual agent's tau_u");
  app.add_option("--graph", graph,
                 "directed-ring (UAV i hears UAV i-1), bidirectional-ring, knn (each UAV hears its --k nearest "
                 "references), random (strongly connected, every UAV hears --degree others; seeded)")
      ->check(CLI::IsMember({"directed-ring", "bidirectional-ring", "knn", "random"}))
      ->capture_default_str();
  app.add_option("--k", k, "knn: in-neighbours per UAV, 1..N-1 (default 2)");
  app.add_option("--degree", degree, "random: in-degree of every UAV, 1..N-1 (default 2)");
  app.add_option("--pinning", pinning, "all: b_i = 1 for every UAV (the paper); first: b_1 = 1 only")
      ->check(CLI::IsMember({"all", "first"}))
      ->capture_default_str();
  app.add_option("--airframes", airframes,
                 "base: the --base scenario's airframes cyclically (Table 2 for config/paper.yaml); spread: each "
                 "value drawn within --airframe-spread of its airframe (seeded)")
      ->check(CLI::IsMember({"base", "spread"}))
      ->capture_default_str();
  app.add_option("--airframe-spread", airframe_spread, "spread: relative half-width, in [0, 0.5) (default 0.05)");
  app.add_option("--initial-spread", p.initial_spread, "[m] each initial position within this of its reference (xy, z = 0)")
      ->capture_default_str();
  app.add_option("--min-separation", p.min_separation, "[m] least distance between two initial positions (and two references)")
      ->capture_default_str();
  app.add_option("--seed", p.seed, "seed of every random draw")->capture_default_str();
  app.add_option("--name", name, "the scenario's name (default gen-<formation>-<graph>-n<N>-s<seed>)");
  app.add_option("--base", base, "the scenario the file extends; written relative to the output file")->capture_default_str();
  app.add_option("--out,-o", out, "output file, - for stdout")->capture_default_str();
  app.add_flag("--overwrite", overwrite, "replace --out if it exists");

  return hfc::app::run(app, argc, argv, [&]() -> int {
    using hfc::ConfigError;
    const std::map<std::string, FormationKind> formations{
        {"circle", FormationKind::kCircle}, {"grid", FormationKind::kGrid}, {"line", FormationKind::kLine}, {"wedge", FormationKind::kWedge}};
    const std::map<std::string, GraphKind> graphs{{"directed-ring", GraphKind::kDirectedRing},
                                                  {"bidirectional-ring", GraphKind::kBidirectionalRing},
                                                  {"knn", GraphKind::kNearest},
                                                  {"random", GraphKind::kRandom}};
    p.formation = formations.at(formation);
    p.graph = graphs.at(graph);
    p.airframes = airframes == "base" ? AirframeKind::kBase : AirframeKind::kSpread;
    p.pin_all = pinning == "all";
    // An option that the other choices would ignore is refused, not silently dropped.
    if (k && p.graph != GraphKind::kNearest) throw ConfigError({"--k: only with --graph knn, not " + graph});
    if (degree && p.graph != GraphKind::kRandom) throw ConfigError({"--degree: only with --graph random, not " + graph});
    if (radius && p.formation == FormationKind::kCircle)
      throw ConfigError({"--radius: a circle's radius follows from --spacing and --uavs; --radius is for grid, line, wedge"});
    if (airframe_spread && p.airframes != AirframeKind::kSpread)
      throw ConfigError({"--airframe-spread: only with --airframes spread"});
    if (k) p.k = *k;
    if (degree) p.degree = *degree;
    if (radius) p.radius = *radius;
    if (airframe_spread) p.airframe_spread = *airframe_spread;

    // The airframes come from the base scenario (config/paper.yaml: Table 2), loaded as strictly as any.
    if (!fs::is_regular_file(base)) throw ConfigError({"--base: " + base + " is not a file"});
    // So do the reference's speed and the limits of what a formation can fly (scenario_generator.hpp).
    const hfc::Scenario b = hfc::load_scenario(base);
    for (const hfc::UavConfig& u : b.uavs) p.base_airframes.push_back(u.airframe);
    p.base_radius = b.reference.radius;
    p.base_omega = b.reference.omega;
    p.tau_u = b.virtual_agent.tau_u;
    p.base_identity_activation = b.observer.activation == hfc::agents::NeuralObserver::Activation::kIdentity;
    p.phi_max = b.observer.phi_max;
    p.speed = speed;

    hfc::tools::GeneratedScenario g;
    try {
      g = hfc::tools::generate(p);
    } catch (const hfc::tools::GeneratorError& e) {
      throw ConfigError({e.what()});
    }

    const bool to_stdout = out == "-";
    const fs::path out_path = to_stdout ? fs::current_path() / "stdout.yaml" : fs::absolute(out);
    if (!to_stdout && fs::exists(out_path) && !overwrite)
      throw ConfigError({"--out: " + out + " exists; pass --overwrite to replace it"});
    hfc::tools::YamlHeader h;
    h.command_line = shell_line(hfc::app::provenance().command_line);
    h.name = name.empty() ? "gen-" + formation + "-" + graph + "-n" + std::to_string(p.uavs) + "-s" + std::to_string(p.seed) : name;
    h.extends = fs::relative(fs::absolute(base), out_path.parent_path()).generic_string();
    const std::string text = hfc::tools::to_yaml(g, h);
    // The strict loader, as hfc_sim will read it (bases resolved relative to where it is written).
    hfc::parse_scenario(text, out_path.string());

    if (to_stdout) {
      std::fputs(text.c_str(), stdout);
      return std::fflush(stdout) == 0 && !std::ferror(stdout) ? hfc::kExitOk : hfc::kExitFailure;
    }
    const fs::path tmp = out_path.string() + ".tmp";
    if (std::error_code ec; !fs::create_directories(out_path.parent_path(), ec) && ec)  // runs/ as hfc_sim makes it
      throw ConfigError({"--out: cannot create " + out_path.parent_path().string() + ": " + ec.message()});
    {
      std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
      f << text;
      f.close();
      if (!f) throw std::runtime_error("cannot write " + tmp.string());
    }
    fs::rename(tmp, out_path);
    std::printf("wrote %s: %d UAVs, %s formation, %s graph (Lemma 1: min eigenvalue of Q %.4g), seed %llu\n", out.c_str(),
                p.uavs, formation.c_str(), graph.c_str(), g.lemma1_q_min_eigenvalue, static_cast<unsigned long long>(p.seed));
    return hfc::kExitOk;
  });
}
