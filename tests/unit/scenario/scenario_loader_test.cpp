#include "scenario/scenario_loader.hpp"

#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hfc {
namespace {

using testing::HasSubstr;

const std::string kPaper = std::string(HFC_SOURCE_DIR) + "/config/paper.yaml";

std::string paper_text() {
  std::ifstream in(kPaper);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "test setup: '" << from << "' not in paper.yaml";
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

/// All messages of the ConfigError that parsing `text` throws, joined by newlines ("" if it loads).
std::string errors(const std::string& text, const ScenarioOverrides& o = {}) {
  try {
    parse_scenario(text, "bad.yaml", o);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

/// Writes an overlay that extends paper.yaml.
std::string overlay(const std::string& name, const std::string& body) {
  const auto dir = std::filesystem::temp_directory_path() / "hfc_loader_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << "extends: " << kPaper << "\n" << body;
  return path.string();
}

TEST(ScenarioLoader, LoadsThePaperScenarioExactly) {
  const Scenario s = load_scenario(kPaper);
  EXPECT_EQ(s.name, "paper");
  EXPECT_EQ(s.size(), 6);
  EXPECT_DOUBLE_EQ(s.t_step, 0.001);
  EXPECT_DOUBLE_EQ(s.duration, 120.0);
  EXPECT_EQ(s.total_steps(), 120000);
  EXPECT_EQ(s.variant, agents::Variant::kTsc);
  EXPECT_EQ(s.record_every_steps, 10);
  // Table 2, all 42 values, typed from the paper: m_i, R_i, J_x, J_y, J_z, K_i, v_i.
  constexpr double kTable2[6][7] = {{2.08, 0.29, 1.25, 1.24, 2.50, 1.2e-2, 5.1e-2},
                                    {2.10, 0.31, 1.23, 1.25, 2.52, 1.3e-2, 5.2e-2},
                                    {2.11, 0.30, 1.24, 1.24, 2.51, 1.4e-2, 4.9e-2},
                                    {2.10, 0.32, 1.23, 1.26, 2.49, 1.1e-2, 5.1e-2},
                                    {2.09, 0.34, 1.24, 1.23, 2.50, 1.2e-2, 4.8e-2},
                                    {2.12, 0.33, 1.25, 1.26, 2.53, 1.3e-2, 5.3e-2}};
  for (int i = 0; i < 6; ++i) {
    const AirframeParams& a = s.uavs[static_cast<size_t>(i)].airframe;
    const double* row = kTable2[i];
    EXPECT_DOUBLE_EQ(a.mass, row[0]) << "UAV " << i + 1;
    EXPECT_DOUBLE_EQ(a.arm_length, row[1]) << "UAV " << i + 1;
    EXPECT_DOUBLE_EQ(a.inertia(0), row[2]) << "UAV " << i + 1;
    EXPECT_DOUBLE_EQ(a.inertia(1), row[3]) << "UAV " << i + 1;
    EXPECT_DOUBLE_EQ(a.inertia(2), row[4]) << "UAV " << i + 1;
    EXPECT_DOUBLE_EQ(a.drag, row[5]) << "UAV " << i + 1;
    EXPECT_DOUBLE_EQ(a.yaw_coefficient, row[6]) << "UAV " << i + 1;
    EXPECT_DOUBLE_EQ(a.gravity, 9.81);
  }
  EXPECT_EQ(s.uavs[2].initial_position, Vec3(-2, -4, 0));
  // Directed ring: UAV 1 hears UAV 6.
  EXPECT_EQ(s.graph->in_neighbours(0)[0].index, 5);
  // Gains and derived settings.
  EXPECT_DOUBLE_EQ(s.observer.eta1, 20.0);
  EXPECT_DOUBLE_EQ(s.virtual_agent.tau_u, 0.19);
  EXPECT_NEAR(s.reference.phase_step, M_PI / 3, 1e-15);
  EXPECT_NEAR(s.disturbance.phase_step(3), -M_PI / 6, 1e-15);
  EXPECT_EQ(s.controller_params(0).differentiator.tsc_window_steps, 10);
  // DDS timeouts: rebuild_after defaults to twice the step timeout.
  EXPECT_DOUBLE_EQ(s.dds.step_timeout, 10.0);
  EXPECT_DOUBLE_EQ(s.dds.rebuild_after, 20.0);
}

TEST(ScenarioLoader, ResolvesTheProfilesFileAgainstTheFileThatNamesIt) {
  // Given a relative config path (as users type it) and an overlay in another directory,
  // Then dds.profiles resolves to config/dds/hfc_profiles.xml, which exists.
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(HFC_SOURCE_DIR);
  const Scenario direct = load_scenario("config/paper.yaml");
  std::filesystem::current_path(cwd);
  EXPECT_TRUE(std::filesystem::exists(direct.dds.profiles_file)) << direct.dds.profiles_file;
  const Scenario via_overlay = load_scenario(overlay("elsewhere.yaml", "name: y\n"));
  EXPECT_EQ(std::filesystem::weakly_canonical(via_overlay.dds.profiles_file),
            std::filesystem::weakly_canonical(direct.dds.profiles_file));
}

TEST(ScenarioLoader, ExtendsMergesOverTheBase) {
  const Scenario s = load_scenario(overlay("long.yaml", "name: x\nsimulation: {duration: 300.0}\n"));
  EXPECT_EQ(s.name, "x");
  EXPECT_DOUBLE_EQ(s.duration, 300.0);
  EXPECT_DOUBLE_EQ(s.t_step, 0.001);  // kept from the base
  EXPECT_EQ(s.size(), 6);
}

TEST(ScenarioLoader, ReadsAFormationOffsetIntoThatUavsReference) {
  // Given the paper scenario with UAV 2's formation_offset set (absent: zero, Eq (46) exactly)
  const std::string text =
      replaced(paper_text(), "initial_position: [1.0, 2.0, 0.0]}", "initial_position: [1.0, 2.0, 0.0], formation_offset: [0.5, -1, 2]}");
  // When it is loaded
  const Scenario s = parse_scenario(text, "paper.yaml");
  // Then UAV 2's controller gets d_2 and UAV 1's stays zero
  EXPECT_EQ(s.uavs[1].formation_offset, Vec3(0.5, -1, 2));
  EXPECT_EQ(s.controller_params(1).reference.offset, Vec3(0.5, -1, 2));
  EXPECT_EQ(s.controller_params(0).reference.offset, Vec3::Zero());
  EXPECT_THAT(errors(replaced(text, "formation_offset: [0.5, -1, 2]", "formation_offset: [0.5, -1]")),
              HasSubstr("bad.yaml:uavs[1].formation_offset:"));
}

TEST(ScenarioLoader, OverridesAreAppliedAndValidated) {
  ScenarioOverrides o;
  o.variant = agents::Variant::kToc;
  o.duration = 20.0;
  const Scenario s = parse_scenario(paper_text(), "paper.yaml", o);
  EXPECT_EQ(s.variant, agents::Variant::kToc);
  EXPECT_EQ(s.total_steps(), 20000);
  ScenarioOverrides bad;
  bad.t_step = 0.003;  // record_every = 0.01 s is no multiple of it
  EXPECT_THAT(errors(paper_text(), bad), HasSubstr("bad.yaml:simulation.record_every: must be a positive multiple"));
}

TEST(ScenarioLoader, AChangedStepKeepsThePapersTenStepDifferentiatorWindow) {
  // Section 4, Eq (39): t_diff = 10 t_step.  A window in seconds (0.01 s) gave 5 steps at t_step = 2 ms.
  for (const double t_step : {0.001, 0.002, 0.0005}) {
    ScenarioOverrides o;
    o.t_step = t_step;
    const Scenario s = parse_scenario(paper_text(), "paper.yaml", o);
    EXPECT_EQ(s.controller_params(0).differentiator.tsc_window_steps, 10) << t_step;
  }
  const Scenario s = parse_scenario(replaced(paper_text(), "t_diff_steps: 10", "t_diff_steps: 3"), "paper.yaml");
  EXPECT_EQ(s.controller_params(5).differentiator.tsc_window_steps, 3);
}

struct Malformed {
  const char* name;
  std::string text;
  const char* expected;
};

class ScenarioLoaderRejects : public testing::TestWithParam<Malformed> {};

TEST_P(ScenarioLoaderRejects, WithFileKeyAndReason) {
  const std::string e = errors(GetParam().text);
  EXPECT_THAT(e, HasSubstr(GetParam().expected)) << e;
}

const std::string P = paper_text();

INSTANTIATE_TEST_SUITE_P(
    MalformedConfigs, ScenarioLoaderRejects,
    testing::Values(
        Malformed{"UnknownTopLevelKey", P + "\nfoo: 1\n", "bad.yaml:foo: unknown key"},
        Malformed{"UnknownNestedKey", replaced(P, "eta2: 0.5", "eta2: 0.5, etaa: 1"), "bad.yaml:observer.etaa: unknown key"},
        Malformed{"MissingRequired", replaced(P, "  t_step: 0.001", ""), "bad.yaml:simulation.t_step: is required"},
        Malformed{"NegativeMass", replaced(P, "mass: 2.10, arm_length: 0.31", "mass: -2.10, arm_length: 0.31"),
                  "bad.yaml:uavs[1].mass: must be > 0, got -2.1"},
        Malformed{"InertiaWrongSize", replaced(P, "inertia: [1.25, 1.24, 2.50]", "inertia: [1.25, 1.24]"),
                  "bad.yaml:uavs[0].inertia: must have 3 entries, got 2"},
        Malformed{"TDiffInSeconds", replaced(P, "t_diff_steps: 10", "t_diff: 0.01"),
                  "bad.yaml:differentiator.t_diff: replaced by differentiator.t_diff_steps"},
        Malformed{"TDiffStepsZero", replaced(P, "t_diff_steps: 10", "t_diff_steps: 0"),
                  "bad.yaml:differentiator.t_diff_steps: must be an integer from 1 to 1000000"},
        Malformed{"TDiffStepsFraction", replaced(P, "t_diff_steps: 10", "t_diff_steps: 2.5"),
                  "bad.yaml:differentiator.t_diff_steps"},
        Malformed{"AdjacencyWrongRows", replaced(P, "    - [0, 0, 0, 0, 1, 0]\n", ""),
                  "bad.yaml:graph.adjacency: must have 6 rows, got 5"},
        Malformed{"GraphNotStronglyConnected", replaced(P, "- [1, 0, 0, 0, 0, 0]", "- [0, 0, 0, 0, 0, 0]"),
                  "bad.yaml:graph: graph is not strongly connected"},
        Malformed{"NoPinning", replaced(P, "pinning: [1, 1, 1, 1, 1, 1]", "pinning: [0, 0, 0, 0, 0, 0]"),
                  "bad.yaml:graph: Lemma 1 needs at least one b_i > 0"},
        Malformed{"BadVariant", replaced(P, "variant: tsc", "variant: fast"),
                  "bad.yaml:simulation.variant: must be one of toc, tsc, got 'fast'"},
        Malformed{"NotANumber", replaced(P, "eta1: 20.0", "eta1: twenty"),
                  "bad.yaml:observer.eta1: must be a number, got 'twenty'"},
        Malformed{"NaN", replaced(P, "gravity: 9.81", "gravity: .nan"), "bad.yaml:gravity: must be finite"},
        Malformed{"IdsOutOfOrder", replaced(P, "{id: 2,", "{id: 7,"),
                  "bad.yaml:uavs[1].id: UAV ids must be 1, 2, ... in list order; expected 2, got 7"},
        Malformed{"OneUav", "schema: 1\nname: x\nsimulation: {t_step: 0.001, duration: 1}\nuavs: [{id: 1}]\n",
                  "bad.yaml:uavs: needs at least 2 UAVs, got 1"},
        Malformed{"UnknownDiscretisation", replaced(P, "discretisation: extrapolated_rk4", "discretisation: magic"),
                  "bad.yaml:observer.discretisation: must be one of"},
        Malformed{"InvalidYaml", "schema: 1\nname: [unclosed\n", "bad.yaml:(yaml): not valid YAML"},
        Malformed{"RecordEveryNotMultiple", replaced(P, "record_every: 0.01", "record_every: 0.0015"),
                  "bad.yaml:simulation.record_every: must be a positive multiple"},
        Malformed{"ZeroDuration", replaced(P, "duration: 120.0", "duration: 0"),
                  "bad.yaml:simulation.duration: must be > 0, got 0"},
        Malformed{"NegativeGain", replaced(P, "position_loop: {lambda: 2.0", "position_loop: {lambda: -2.0"),
                  "bad.yaml:position_loop.lambda: must be > 0, got -2"},
        Malformed{"BadDiscoveryServer", replaced(P, "  rate_factor: 1.0 ", "  discovery_server: 10.0.0.1:99999\n  rate_factor: 1.0 "),
                  "bad.yaml:dds.discovery_server: '10.0.0.1:99999': port '99999' is not in 1..65535"},
        Malformed{"RebuildBeforeTheStepTimeout",
                  replaced(P, "  rate_factor: 1.0 ", "  rebuild_after: 14.0\n  rate_factor: 1.0 "),
                  "bad.yaml:dds.rebuild_after: must be at least 1.5 x dds.step_timeout"},
        Malformed{"NotAMapping", replaced(P, "introduction: {gamma1: 4.0, gamma2: 2.0}", "introduction: [4, 2]"),
                  "bad.yaml:introduction: must be a mapping"}),
    [](const testing::TestParamInfo<Malformed>& p) { return std::string(p.param.name); });

// Malformed input that used to abort (list or map keys), pass silently (duplicates), hang (sizes that
// cannot finish, aliases that multiply) or crash (an alias to itself).
INSTANTIATE_TEST_SUITE_P(
    HostileConfigs, ScenarioLoaderRejects,
    testing::Values(
        Malformed{"ListAsKey", P + "? [a, b]\n: 1\n", "bad.yaml:(top level): a key must be a plain name, got a list"},
        Malformed{"MapAsKey", P + "? {a: 1}\n: 1\n", "bad.yaml:(top level): a key must be a plain name, got a mapping"},
        Malformed{"NestedListAsKey", replaced(P, "eta2: 0.5", "eta2: 0.5, [x]: 1"),
                  "bad.yaml:observer: a key must be a plain name, got a list"},
        Malformed{"DuplicateTopLevelKey", P + "name: again\n", "bad.yaml:name: duplicate key (first on line"},
        Malformed{"DuplicateNestedKey", replaced(P, "eta2: 0.5", "eta2: 0.5, eta1: 3"),
                  "bad.yaml:observer.eta1: duplicate key"},
        Malformed{"DuplicateInAList", replaced(P, "{id: 2,", "{id: 2, id: 3,"), "bad.yaml:uavs[1].id: duplicate key"},
        Malformed{"AliasToItself", P + "loop: &x {a: *x}\n", "nested deeper than 64 levels"},
        Malformed{"AliasesThatMultiply",
                  P + "a: &a [1, 2, 3, 4, 5, 6, 7, 8, 9]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a]\n"
                      "c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b]\nd: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c]\n"
                      "e: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d]\nf: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e]\n"
                      "g: &g [*f, *f, *f, *f, *f, *f, *f, *f, *f]\nh: [*g, *g, *g, *g, *g, *g, *g, *g, *g]\n",
                  "expands to more than 2000000 values"},
        Malformed{"TooManySteps", replaced(P, "t_step: 0.001 ", "t_step: 0.000000001 "),
                  "bad.yaml:simulation.duration: is 1.2e+11 control steps (duration / t_step), over limits.max_steps = "
                  "1e+08; raise limits.max_steps"},
        Malformed{"TooManySubsteps", replaced(P, "plant_substeps: 1 ", "plant_substeps: 2000000000 "),
                  "bad.yaml:simulation.plant_substeps: is over limits.max_plant_substeps = 1000"},
        Malformed{"CsvTooLarge", replaced(P, "duration: 120.0", "duration: 100000.0"),
                  "bad.yaml:simulation.record_every: timeseries.csv would be about"},
        Malformed{"LimitNotANumber", P + "limits: {max_steps: lots}\n", "bad.yaml:limits.max_steps: must be a number"},
        Malformed{"UnknownLimit", P + "limits: {max_ram: 1}\n", "bad.yaml:limits.max_ram: unknown key"},
        Malformed{"EmptyExtends", "extends: ''\n", "bad.yaml:extends: must be a file name"},
        Malformed{"ExtendsAList", "extends: [a.yaml]\n", "bad.yaml:extends: must be a file name"},
        Malformed{"ExtendsADevice", "extends: /dev/zero\n", "bad.yaml:extends: /dev/zero is not a regular file"},
        Malformed{"ExtendsADirectory", "extends: /tmp\n", "bad.yaml:extends: /tmp is a directory, not a file"},
        Malformed{"ExtendsNothing", "extends: /nonexistent/x.yaml\n",
                  "bad.yaml:extends: cannot open the file /nonexistent/x.yaml"},
        Malformed{"TopLevelList", "- 1\n- 2\n", "bad.yaml:(top level): must be a mapping of keys to values"},
        Malformed{"TopLevelScalar", "just text\n", "bad.yaml:(top level): must be a mapping of keys to values"},
        Malformed{"TabsInYaml", "schema: 1\n\tname: x\n", "bad.yaml:(yaml): not valid YAML"},
        Malformed{"DeeplyNested", std::string(3000, '[') + std::string(3000, ']') + "\n", "bad.yaml:(yaml)"},
        Malformed{"HugeInteger", replaced(P, "plant_substeps: 1 ", "plant_substeps: 99999999999999999999 "),
                  "bad.yaml:simulation.plant_substeps: must be an integer"},
        Malformed{"BinaryTag", replaced(P, "eta1: 20.0", "eta1: !!binary aGVsbG8="), "bad.yaml:observer.eta1: must be a number"}),
    [](const testing::TestParamInfo<Malformed>& p) { return std::string(p.param.name); });

/// All messages when parsing paper.yaml with overrides o.
std::string override_errors(const ScenarioOverrides& o) { return errors(P, o); }

ScenarioOverrides sets(std::vector<SetOverride> v) {
  ScenarioOverrides o;
  o.sets = std::move(v);
  return o;
}

TEST(ScenarioLoader, CommandLineValuesAreCheckedLikeTheFileAndNamed) {
  // --duration as the user typed it: empty, inf, nan and negative give one message each, naming the flag.
  auto one = [](const std::string& text) { return override_errors(sets({{"--duration", "simulation.duration", text}})); };
  EXPECT_EQ(one(""), "--duration: needs a value after '='");
  EXPECT_EQ(one("inf"), "--duration (simulation.duration): must be a number, got 'inf'");
  EXPECT_EQ(one("nan"), "--duration (simulation.duration): must be a number, got 'nan'");
  EXPECT_EQ(one(".inf"), "--duration (simulation.duration): must be finite, got '.inf'");
  EXPECT_EQ(one("-3"), "--duration (simulation.duration): must be > 0, got -3");
  EXPECT_THAT(one("1e12"), HasSubstr("--duration (simulation.duration): is 1e+15 control steps"));
  // Typed overrides that are not finite never reach the tree.
  ScenarioOverrides typed;
  typed.duration = std::numeric_limits<double>::infinity();
  EXPECT_EQ(override_errors(typed), "--duration: must be a finite number, got inf");
  // The value is applied exactly: 1e-7 is not 0.000000.
  ScenarioOverrides rate;
  rate.sets = {{"--rate-factor", "dds.rate_factor", "1e-7"}};
  EXPECT_DOUBLE_EQ(parse_scenario(P, "p.yaml", rate).dds.rate_factor, 1e-7);
}

TEST(ScenarioLoader, SetOverridesAnyKeyBeforeValidation) {
  const Scenario s = parse_scenario(P, "p.yaml",
                                    sets({parse_set_argument("simulation.duration=2.5"),
                                          parse_set_argument("uavs[2].mass=2.5"),
                                          parse_set_argument("observer.eta1=7"),
                                          parse_set_argument("faults.seed=9")}));
  EXPECT_DOUBLE_EQ(s.duration, 2.5);
  EXPECT_DOUBLE_EQ(s.uavs[2].airframe.mass, 2.5);
  EXPECT_DOUBLE_EQ(s.observer.eta1, 7.0);
  EXPECT_EQ(s.faults.seed, 9u);
  // The resolved configuration says what was overridden, and holds the new values.
  EXPECT_THAT(s.resolved_yaml, HasSubstr("command line: --set simulation.duration=2.5"));
  EXPECT_THAT(s.resolved_yaml, HasSubstr("duration: 2.5"));
  const Scenario again = parse_scenario(s.resolved_yaml, "resolved.yaml");
  EXPECT_DOUBLE_EQ(again.uavs[2].airframe.mass, 2.5);
}

TEST(ScenarioLoader, SetOverridesAreRefusedWithTheirFlag) {
  EXPECT_EQ(override_errors(sets({parse_set_argument("observer.eta1=-1")})),
            "--set observer.eta1 (observer.eta1): must be > 0, got -1");
  EXPECT_EQ(override_errors(sets({parse_set_argument("observer.etaa=1")})),
            "--set observer.etaa (observer.etaa): unknown key");
  EXPECT_EQ(override_errors(sets({parse_set_argument("name.x=1")})), "--set name.x: 'name' is not a mapping");
  EXPECT_EQ(override_errors(sets({parse_set_argument("uavs[9].mass=1")})),
            "--set uavs[9].mass: 'uavs' has 6 entries, no [9]");
  EXPECT_EQ(override_errors(sets({parse_set_argument("uavs[x].mass=1")})),
            "--set uavs[x].mass: 'uavs[x].mass': [x] is not a list index");
  EXPECT_THAT(override_errors(sets({parse_set_argument("observer.eta1=[1, 2")})),
              HasSubstr("--set observer.eta1: the value '[1, 2' is not valid YAML"));
  try {
    parse_set_argument("observer.eta1");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--set 'observer.eta1': must be key.path=value"));
  }
}

TEST(ScenarioLoader, RefusesFilesThatAreNotRegularOrTooLarge) {
  for (const auto& [path, message] : std::vector<std::pair<std::string, std::string>>{
           {"/dev/zero", "/dev/zero: is not a regular file"},
           {"/tmp", "/tmp: is a directory, not a file"},
           {"/nonexistent.yaml", "/nonexistent.yaml: cannot open the file"}}) {
    try {
      load_scenario(path);
      FAIL() << path;
    } catch (const ConfigError& e) {
      EXPECT_THAT(e.what(), HasSubstr(message));
    }
  }
  const auto big = std::filesystem::temp_directory_path() / "hfc_loader_test_big.yaml";
  {
    std::ofstream out(big);
    out << "name: x\n# " << std::string(kMaxConfigFileBytes, 'x') << "\n";
  }
  try {
    load_scenario(big.string());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("configuration files are limited to 16 MiB"));
  }
  std::filesystem::remove(big);
}

TEST(ScenarioLoader, FindsAnExtendsCycleThroughASymlinkedDirectory) {
  const auto dir = std::filesystem::temp_directory_path() / "hfc_loader_symlink_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "real");
  std::filesystem::create_directory_symlink(dir / "real", dir / "link");
  std::ofstream(dir / "real" / "a.yaml") << "extends: ../link/a.yaml\n";
  try {
    load_scenario((dir / "real" / "a.yaml").string());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("extends: cycle through"));
    EXPECT_EQ(e.messages().size(), 1u);
  }
  std::filesystem::remove_all(dir);
}

TEST(ScenarioLoader, RecordsEveryFileItRead) {
  const std::string o = overlay("sources.yaml", "name: x\n");
  const Scenario s = load_scenario(o);
  ASSERT_EQ(s.sources.size(), 2u);
  EXPECT_EQ(s.sources[0], std::filesystem::weakly_canonical(o).string());
  EXPECT_EQ(s.sources[1], std::filesystem::weakly_canonical(kPaper).string());
}

// --- faults: -----------------------------------------------------------------------------------------

const std::string kBidirectional = std::string(HFC_SOURCE_DIR) + "/config/paper_bidirectional.yaml";

/// paper.yaml with a faults section appended (paper.yaml has none).
std::string with_faults(const std::string& section) { return P + "\nfaults:\n" + section; }

TEST(ScenarioLoader, NoFaultsSectionMeansNoFaults) {
  const Scenario s = load_scenario(kPaper);
  EXPECT_FALSE(s.faults.any());
  EXPECT_TRUE(s.faults.edges.empty());
  EXPECT_TRUE(s.faults.command_links.empty());
  EXPECT_TRUE(s.faults.state_links.empty());
  EXPECT_EQ(s.faults.failsafe, Failsafe::kLevel);
  EXPECT_DOUBLE_EQ(s.faults.stale_after, 0.5);
  EXPECT_DOUBLE_EQ(s.faults.command_timeout, 1.0);
  EXPECT_DOUBLE_EQ(s.faults.resync_after, 1.0);
  EXPECT_DOUBLE_EQ(s.faults.max_motor_force, 50.0);
}

TEST(ScenarioLoader, ReadsAFaultsSectionAndLaterEntriesRefineEarlierOnes) {
  const Scenario s = parse_scenario(with_faults(R"(  seed: 5
  stale_after: 0.25
  command_timeout: 0.75
  resync_after: 2.0
  failsafe: cut
  max_motor_force: 20.0
  edges:
    - {edge: all, drop: 0.1}
    - {edge: "2->3", drop: 0.3, delay_steps: 4, blackouts: [[1.0, 2.0], [3.0, 3.5]]}
    - {edge: "4->*", p_good_bad: 0.01, p_bad_good: 0.25}
  uavs:
    - {uav: all, command: {drop: 0.01}}
    - {uav: 2, command: {blackouts: [[5.0, 6.0]]}, state: {drop: 0.05}}
)"),
                                    "faults.yaml");
  const FaultsConfig& f = s.faults;
  EXPECT_EQ(f.seed, 5u);
  EXPECT_DOUBLE_EQ(f.stale_after, 0.25);
  EXPECT_DOUBLE_EQ(f.command_timeout, 0.75);
  EXPECT_DOUBLE_EQ(f.resync_after, 2.0);
  EXPECT_EQ(f.failsafe, Failsafe::kCutMotors);
  EXPECT_DOUBLE_EQ(f.max_motor_force, 20.0);
  EXPECT_DOUBLE_EQ(s.controller_params(0).max_motor_force, 20.0);  // the actuator limit reaches the agents
  EXPECT_TRUE(f.any());
  // "all": every edge j -> i of the directed ring (UAV i hears UAV i-1), and no other.
  ASSERT_EQ(f.edges.size(), 6u);
  for (const auto& e : std::vector<std::pair<int, int>>{{6, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 6}})
    ASSERT_TRUE(f.edges.count(e)) << e.first << "->" << e.second;
  EXPECT_DOUBLE_EQ(f.edges.at({6, 1}).drop, 0.1);
  EXPECT_EQ(f.edges.at({6, 1}).delay_steps, 0);
  EXPECT_FALSE(f.edges.at({6, 1}).burst());
  // "2->3" refines "all": its own drop, delay and windows.
  const FaultSpec& e23 = f.edges.at({2, 3});
  EXPECT_DOUBLE_EQ(e23.drop, 0.3);
  EXPECT_EQ(e23.delay_steps, 4);
  ASSERT_EQ(e23.blackouts.size(), 2u);
  EXPECT_EQ(e23.blackouts[0], (std::pair{1.0, 2.0}));
  EXPECT_EQ(e23.blackouts[1], (std::pair{3.0, 3.5}));
  // "4->*" (every edge out of UAV 4: only 4 -> 5) adds bursts and keeps the drop of "all".
  const FaultSpec& e45 = f.edges.at({4, 5});
  EXPECT_DOUBLE_EQ(e45.drop, 0.1);
  EXPECT_DOUBLE_EQ(e45.p_good_bad, 0.01);
  EXPECT_DOUBLE_EQ(e45.p_bad_good, 0.25);
  EXPECT_DOUBLE_EQ(f.edges.at({3, 4}).p_good_bad, 0.0);
  // uavs: "all" for every command link, then UAV 2 refined; only UAV 2 has a state link entry.
  ASSERT_EQ(f.command_links.size(), 6u);
  EXPECT_DOUBLE_EQ(f.command_links.at(6).drop, 0.01);
  EXPECT_TRUE(f.command_links.at(6).blackouts.empty());
  EXPECT_DOUBLE_EQ(f.command_links.at(2).drop, 0.01);
  ASSERT_EQ(f.command_links.at(2).blackouts.size(), 1u);
  EXPECT_EQ(f.command_links.at(2).blackouts[0], (std::pair{5.0, 6.0}));
  ASSERT_EQ(f.state_links.size(), 1u);
  EXPECT_DOUBLE_EQ(f.state_links.at(2).drop, 0.05);
}

TEST(ScenarioLoader, ReadsEveryFailsafeName) {
  EXPECT_EQ(parse_scenario(with_faults("  failsafe: hover\n"), "f.yaml").faults.failsafe, Failsafe::kHover);
  EXPECT_EQ(parse_scenario(with_faults("  failsafe: level\n"), "f.yaml").faults.failsafe, Failsafe::kLevel);
  EXPECT_EQ(parse_scenario(with_faults("  failsafe: cut\n"), "f.yaml").faults.failsafe, Failsafe::kCutMotors);
}

TEST(ScenarioLoader, StarEdgesSelectEveryEdgeIntoOrOutOfAUav) {
  // Given the bidirectional ring, "*->3" is 2 -> 3 and 4 -> 3, and "5->*" is 5 -> 4 and 5 -> 6.
  const Scenario s = parse_scenario("extends: " + kBidirectional + R"(
faults:
  edges:
    - {edge: "*->3", blackouts: [[10.0, 20.0]]}
    - {edge: "5->*", drop: 0.2}
)",
                                    "star.yaml");
  const auto& e = s.faults.edges;
  ASSERT_EQ(e.size(), 4u);
  ASSERT_TRUE(e.count({2, 3}));
  ASSERT_TRUE(e.count({4, 3}));
  ASSERT_TRUE(e.count({5, 4}));
  ASSERT_TRUE(e.count({5, 6}));
  EXPECT_EQ(e.at({4, 3}).blackouts, (std::vector<std::pair<double, double>>{{10.0, 20.0}}));
  EXPECT_DOUBLE_EQ(e.at({4, 3}).drop, 0.0);
  EXPECT_DOUBLE_EQ(e.at({5, 6}).drop, 0.2);
  EXPECT_TRUE(e.at({5, 6}).blackouts.empty());
}

TEST(ScenarioLoader, ShippedFaultConfigsLoad) {
  // config/faults/*.yaml, as the integration tests and the DDS equality test run them.
  const std::string dir = std::string(HFC_SOURCE_DIR) + "/config/faults/";
  const Scenario loss = load_scenario(dir + "loss20.yaml");
  EXPECT_EQ(loss.faults.seed, 7u);
  ASSERT_EQ(loss.faults.edges.size(), 6u);
  for (const auto& [edge, spec] : loss.faults.edges) EXPECT_DOUBLE_EQ(spec.drop, 0.2);
  const Scenario blackout = load_scenario(dir + "blackout_uav3.yaml");
  ASSERT_EQ(blackout.faults.edges.size(), 1u);
  EXPECT_EQ(blackout.faults.edges.begin()->first, (std::pair{2, 3}));
  const Scenario state = load_scenario(dir + "state_blackout_uav3.yaml");
  ASSERT_EQ(state.faults.state_links.size(), 1u);
  EXPECT_EQ(state.faults.state_links.at(3).blackouts[0], (std::pair{10.0, 12.0}));
  const Scenario mixed = load_scenario(dir + "mixed.yaml");
  EXPECT_EQ(mixed.faults.edges.at({5, 6}).delay_steps, 20);
  EXPECT_DOUBLE_EQ(mixed.faults.edges.at({5, 6}).drop, 0.05);
  EXPECT_DOUBLE_EQ(mixed.faults.edges.at({3, 4}).p_bad_good, 0.2);
  EXPECT_DOUBLE_EQ(mixed.faults.command_timeout, 0.5);
  const Scenario demo = load_scenario(std::string(HFC_SOURCE_DIR) + "/config/dropout_demo.yaml");
  EXPECT_DOUBLE_EQ(demo.duration, 100.0);
  EXPECT_EQ(demo.faults.edges.at({2, 3}).blackouts[0], (std::pair{58.0, 65.0}));
  EXPECT_EQ(demo.faults.command_links.at(4).blackouts[0], (std::pair{68.0, 69.5}));
}

INSTANTIATE_TEST_SUITE_P(
    MalformedFaults, ScenarioLoaderRejects,
    testing::Values(
        Malformed{"DropAboveOne", with_faults("  edges:\n    - {edge: all, drop: 1.5}\n"),
                  "bad.yaml:faults.edges[0].drop: must be in [0, 1], got 1.5"},
        Malformed{"NegativeDrop", with_faults("  uavs:\n    - {uav: 1, state: {drop: -0.1}}\n"),
                  "bad.yaml:faults.uavs[0].state.drop: must be in [0, 1]"},
        Malformed{"EdgeNotInGraph", with_faults("  edges:\n    - {edge: \"7->1\", drop: 0.1}\n"),
                  "bad.yaml:faults.edges[0].edge: '7->1' is not an edge of the graph"},
        Malformed{"EdgeTrailingText", with_faults("  edges:\n    - {edge: \"1->2x\", drop: 0.1}\n"),
                  "bad.yaml:faults.edges[0].edge: must be"},
        Malformed{"UavTrailingText", with_faults("  uavs:\n    - {uav: \"3x\", state: {drop: 0.1}}\n"),
                  "bad.yaml:faults.uavs[0].uav: must be"},
        Malformed{"NegativeSeed", with_faults("  seed: -1\n"), "bad.yaml:faults.seed: must be >= 0"},
        Malformed{"EdgeAgainstTheRing", with_faults("  edges:\n    - {edge: \"3->2\", drop: 0.1}\n"),
                  "bad.yaml:faults.edges[0].edge: '3->2' is not an edge of the graph"},
        Malformed{"EdgeNotParsable", with_faults("  edges:\n    - {edge: x, drop: 0.1}\n"),
                  "bad.yaml:faults.edges[0].edge: must be \"all\", \"j->i\""},
        Malformed{"StarEdgeUnknownUav", with_faults("  edges:\n    - {edge: \"*->9\", drop: 0.1}\n"),
                  "bad.yaml:faults.edges[0].edge: '*->9' must name a UAV id in 1..6"},
        Malformed{"EdgeMissing", with_faults("  edges:\n    - {drop: 0.1}\n"),
                  "bad.yaml:faults.edges[0].edge: is required"},
        Malformed{"BadGoodZero", with_faults("  edges:\n    - {edge: all, p_good_bad: 0.1, p_bad_good: 0}\n"),
                  "bad.yaml:faults.edges[0].p_bad_good: must be in (0, 1]"},
        Malformed{"NegativeDelay", with_faults("  edges:\n    - {edge: \"1->2\", delay_steps: -1}\n"),
                  "bad.yaml:faults.edges[0].delay_steps: must be >= 0, got -1"},
        Malformed{"BlackoutReversed", with_faults("  edges:\n    - {edge: all, blackouts: [[5, 3]]}\n"),
                  "bad.yaml:faults.edges[0].blackouts: window 0 must be [t0, t1) with 0 <= t0 < t1"},
        Malformed{"BlackoutNegative", with_faults("  uavs:\n    - {uav: 2, command: {blackouts: [[1, 2], [-1, 3]]}}\n"),
                  "bad.yaml:faults.uavs[0].command.blackouts: window 1 must be [t0, t1)"},
        Malformed{"UavOutOfRange", with_faults("  uavs:\n    - {uav: 9, command: {drop: 0.1}}\n"),
                  "bad.yaml:faults.uavs[0].uav: must be \"all\" or a UAV id in 1..6, got '9'"},
        Malformed{"UnknownFaultsKey", with_faults("  seed: 1\n  bogus: 2\n"), "bad.yaml:faults.bogus: unknown key"},
        Malformed{"UnknownEdgeKey", with_faults("  edges:\n    - {edge: all, dorp: 0.1}\n"),
                  "bad.yaml:faults.edges[0].dorp: unknown key"},
        Malformed{"DelayOnAStateLink", with_faults("  uavs:\n    - {uav: 3, state: {delay_steps: 2}}\n"),
                  "bad.yaml:faults.uavs[0].state.delay_steps: unknown key"},
        Malformed{"UnknownUavLink", with_faults("  uavs:\n    - {uav: 3, status: {drop: 0.1}}\n"),
                  "bad.yaml:faults.uavs[0].status: unknown key"},
        Malformed{"BadFailsafe", with_faults("  failsafe: bogus\n"),
                  "bad.yaml:faults.failsafe: must be one of cut, hover, level, got 'bogus'"},
        Malformed{"ZeroStaleAfter", with_faults("  stale_after: 0\n"), "bad.yaml:faults.stale_after: must be > 0, got 0"},
        Malformed{"NegativeCommandTimeout", with_faults("  command_timeout: -1\n"),
                  "bad.yaml:faults.command_timeout: must be > 0"},
        Malformed{"ZeroMaxMotorForce", with_faults("  max_motor_force: 0\n"),
                  "bad.yaml:faults.max_motor_force: must be > 0"}),
    [](const testing::TestParamInfo<Malformed>& p) { return std::string(p.param.name); });

TEST(ScenarioLoader, ReportsEveryFaultsProblemAtOnce) {
  const std::string e = errors(with_faults(
      "  failsafe: bogus\n  edges:\n    - {edge: \"7->1\", drop: 1.5}\n  uavs:\n    - {uav: 0, state: {drop: 2}}\n"));
  EXPECT_THAT(e, HasSubstr("faults.failsafe"));
  EXPECT_THAT(e, HasSubstr("faults.edges[0].edge"));
  EXPECT_THAT(e, HasSubstr("faults.edges[0].drop"));
  EXPECT_THAT(e, HasSubstr("faults.uavs[0].uav"));
  EXPECT_THAT(e, HasSubstr("faults.uavs[0].state.drop"));
}

TEST(ScenarioLoader, ReportsEveryProblemAtOnce) {
  std::string t = replaced(P, "eta1: 20.0", "eta1: -1");
  t = replaced(t, "mass: 2.08", "mass: 0");
  t += "\nbogus: true\n";
  const std::string e = errors(t);
  EXPECT_THAT(e, HasSubstr("observer.eta1"));
  EXPECT_THAT(e, HasSubstr("uavs[0].mass"));
  EXPECT_THAT(e, HasSubstr("bogus: unknown key"));
  try {
    parse_scenario(t, "bad.yaml");
  } catch (const ConfigError& ce) {
    EXPECT_EQ(ce.messages().size(), 3u);
  }
}

TEST(ScenarioLoader, RefusesAnExtendsCycleAndAMissingFile) {
  const auto dir = std::filesystem::temp_directory_path() / "hfc_loader_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "a.yaml") << "extends: b.yaml\n";
  std::ofstream(dir / "b.yaml") << "extends: a.yaml\n";
  try {
    load_scenario((dir / "a.yaml").string());
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("extends: cycle"));
  }
  try {
    load_scenario((dir / "does_not_exist.yaml").string());
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot open the file"));
  }
}

}  // namespace
}  // namespace hfc
