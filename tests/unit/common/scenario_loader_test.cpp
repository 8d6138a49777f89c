#include "common/scenario_loader.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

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
  // Table 2, UAV 3 and UAV 6.
  EXPECT_DOUBLE_EQ(s.uavs[2].airframe.mass, 2.11);
  EXPECT_DOUBLE_EQ(s.uavs[2].airframe.drag, 1.4e-2);
  EXPECT_DOUBLE_EQ(s.uavs[5].airframe.inertia(2), 2.53);
  EXPECT_DOUBLE_EQ(s.uavs[5].airframe.yaw_coefficient, 5.3e-2);
  EXPECT_EQ(s.uavs[2].initial_position, Vec3(-2, -4, 0));
  // Directed ring: UAV 1 hears UAV 6.
  EXPECT_EQ(s.graph->in_neighbours(0)[0].index, 5);
  // Gains and derived settings.
  EXPECT_DOUBLE_EQ(s.observer.eta1, 20.0);
  EXPECT_DOUBLE_EQ(s.virtual_agent.tau_u, 0.19);
  EXPECT_NEAR(s.reference.phase_step, M_PI / 3, 1e-15);
  EXPECT_NEAR(s.disturbance.phase_step(3), -M_PI / 6, 1e-15);
  EXPECT_EQ(s.controller_params(0).differentiator.tsc_window_steps, 10);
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

TEST(ScenarioLoader, OverridesAreAppliedAndValidated) {
  ScenarioOverrides o;
  o.variant = agents::Variant::kToc;
  o.duration = 20.0;
  const Scenario s = parse_scenario(paper_text(), "paper.yaml", o);
  EXPECT_EQ(s.variant, agents::Variant::kToc);
  EXPECT_EQ(s.total_steps(), 20000);
  ScenarioOverrides bad;
  bad.t_step = 0.003;  // t_diff = 0.01 is no multiple of it
  EXPECT_THAT(errors(paper_text(), bad), HasSubstr("bad.yaml:differentiator.t_diff: must be a positive multiple"));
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
        Malformed{"TDiffNotMultiple", replaced(P, "t_diff: 0.01", "t_diff: 0.0105"),
                  "bad.yaml:differentiator.t_diff: must be a positive multiple of simulation.t_step"},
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
        Malformed{"NotAMapping", replaced(P, "introduction: {gamma1: 4.0, gamma2: 2.0}", "introduction: [4, 2]"),
                  "bad.yaml:introduction: must be a mapping"}),
    [](const testing::TestParamInfo<Malformed>& p) { return std::string(p.param.name); });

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
