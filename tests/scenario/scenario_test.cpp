// Malformed scenarios are rejected with the file, key path and line.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <unistd.h>

#include <filesystem>
#include <set>

#include "reemvs/core/errors.hpp"
#include "reemvs/core/source_dir.hpp"
#include "reemvs/core/version.hpp"
#include "reemvs/scenario/scenario.hpp"

using namespace reemvs;
namespace fs = std::filesystem;

namespace {
std::filesystem::path fakeFile() { return std::filesystem::path(kSourceDir) / "scenarios" / "test.yaml"; }

struct Bad {
  const char* name;
  const char* yaml;
  const char* key;  // expected key path in the message
  int line;
};

class Malformed : public ::testing::TestWithParam<Bad> {};
}  // namespace

TEST_P(Malformed, IsRejectedWithKeyAndLine) {
  const Bad& b = GetParam();
  try {
    parseScenario(b.yaml, fakeFile());
    FAIL() << b.name << ": accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), b.key) << e.what();
    EXPECT_EQ(e.line(), b.line) << e.what();
    EXPECT_NE(std::string(e.what()).find("test.yaml"), std::string::npos);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Kinds, Malformed,
    ::testing::Values(
        Bad{"unknown_top_key", "name: a\nbogus: 1\n", "bogus", 2},
        Bad{"unknown_nested_key", "hand:\n  lambda: 0.2\n  lamda: 0.3\n", "hand.lamda", 3},
        Bad{"wrong_type_number", "hand:\n  lambda: fast\n", "hand.lambda", 2},
        Bad{"lambda_zero", "hand:\n  lambda: 0\n", "hand.lambda", 2},
        Bad{"negative_rate", "camera:\n  rate_hz: -25\n", "camera.rate_hz", 2},
        Bad{"bias_too_large", "encoders:\n  bias:\n    arm_right_1: 0.6\n", "encoders.bias.arm_right_1", 3},
        Bad{"unknown_joint_in_bias", "encoders:\n  bias:\n    arm_right_9: 0.1\n", "encoders.bias.arm_right_9", 3},
        Bad{"negative_bias_bound", "encoders:\n  bias_bound_rad: -0.01\n", "encoders.bias_bound_rad", 2},
        Bad{"unknown_joint_in_bias_bound", "encoders:\n  bias_bound_by_joint_rad: {head_9: 0.1}\n",
            "encoders.bias_bound_by_joint_rad.head_9", 2},
        Bad{"unknown_joint_in_list", "hand:\n  joints: [arm_right_1, elbow]\n", "hand.joints", 2},
        Bad{"unknown_initial_joint", "initial_q:\n  knee: 0.1\n", "initial_q.knee", 2},
        Bad{"missing_model", "model: nowhere.xml\n", "model", 1},
        Bad{"bad_projector", "hand:\n  projector: huge\n", "hand.projector", 2},
        Bad{"bad_feed_forward", "gaze:\n  feed_forward: arm\n", "gaze.feed_forward", 2},
        Bad{"vector_length", "object:\n  position: [0.1, 0.2]\n", "object.position", 2},
        Bad{"bool_type", "gaze:\n  enabled: maybe\n", "gaze.enabled", 2},
        Bad{"probability_range", "perception:\n  ideal:\n    dropout_probability: 1.5\n",
            "perception.ideal.dropout_probability", 3},
        Bad{"event_window", "events:\n  - marker: hand\n    start_s: 5\n    end_s: 3\n", "events[0].end_s", 2},
        Bad{"missed_band_reversed",
            "perception:\n  ideal:\n    missed_bands:\n      - {marker: 582, from_deg: 60, to_deg: 56}\n",
            "perception.ideal.missed_bands[0].to_deg", 4},
        Bad{"missed_band_marker", "perception:\n  ideal:\n    missed_bands:\n      - {marker: 4096, from_deg: 1, to_deg: 2}\n",
            "perception.ideal.missed_bands[0].marker", 4},
        Bad{"missed_band_angle",
            "perception:\n  ideal:\n    missed_bands:\n      - {marker: 582, from_deg: 41, to_deg: 45, angle: sideways}\n",
            "perception.ideal.missed_bands[0].angle", 4},
        Bad{"aruco_band_reversed",
            "perception:\n  ideal:\n    aruco_bands:\n      - {marker: 582, from_deg: 45, to_deg: 39}\n",
            "perception.ideal.aruco_bands[0].to_deg", 4},
        Bad{"bayer_pattern", "camera:\n  bayer: rgb\n", "camera.bayer", 2},
        Bad{"negative_seed", "seed: -4\n", "seed", 1},
        Bad{"not_a_mapping", "camera: 25\n", "camera", 1},
        Bad{"perception_mode", "perception:\n  mode: lidar\n", "perception.mode", 2},
        Bad{"timestep_range", "timestep_s: 0.5\n", "timestep_s", 1}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Scenario, DefaultsAreThe2013Values) {
  const Scenario s = parseScenario("name: x\n", fakeFile());
  EXPECT_EQ(s.hand.params.gain.lambda, 0.2);
  EXPECT_EQ(s.gaze.params.lambda, 0.5);
  EXPECT_EQ(s.hand.params.max_velocity, 0.2);
  EXPECT_EQ(s.perception.hold_time_s, 1.0);
  EXPECT_EQ(s.camera.rate_hz, 25.0);
  EXPECT_EQ(s.hand.params.projector.type, ProjectorType::Large);
  EXPECT_EQ(s.initialQ()[reemJointIndex("arm_right_4")], 1.65);
}

TEST(Scenario, ResolvedYamlReadsBackToTheSameScenario) {
  Scenario s = parseScenario("name: x\nhand:\n  projector: classical\nencoders:\n  bias:\n    torso_2: 0.03\n", fakeFile());
  const std::string y = toYaml(s);
  const Scenario t = parseScenario(y, fakeFile());
  EXPECT_EQ(toYaml(t), y);
  EXPECT_EQ(t.hand.params.projector.type, ProjectorType::Classical);
  EXPECT_EQ(t.encoderBias()[reemJointIndex("torso_2")], 0.03);
}

TEST(Scenario, BiasBoundIsGlobalUnlessAJointStatesItsOwn) {
  const Scenario s = parseScenario(
      "name: x\nencoders:\n  bias_bound_rad: 0.04\n  bias_bound_by_joint_rad: {head_2: 0.02, torso_1: 0}\n", fakeFile());
  const std::map<std::string, double> b = s.encoderBiasBound();
  EXPECT_EQ(b.at("arm_right_4"), 0.04);
  EXPECT_EQ(b.at("head_2"), 0.02);
  EXPECT_EQ(b.count("torso_1"), 0u);  // its own bound 0: none stated
  EXPECT_TRUE(parseScenario("name: x\n", fakeFile()).encoderBiasBound().empty());
}

// scenarios/reference.yaml documents the schema by setting every key to its
// default: it must parse, and to exactly what an empty file gives.
TEST(Scenario, ReferenceFileSetsEveryKeyToItsDefault) {
  const std::filesystem::path ref = std::filesystem::path(kSourceDir) / "scenarios" / "reference.yaml";
  const Scenario r = loadScenario(ref);
  const Scenario d = parseScenario("name: reference\n", ref);
  EXPECT_EQ(toYaml(r), toYaml(d));
}

// The reader, the writer (toYaml) and the documented schema (reference.yaml)
// name the same keys: a key added to one and not the others fails here.
namespace {
void collectKeys(const YAML::Node& n, const std::string& prefix, std::set<std::string>& out) {
  if (!n.IsMap()) return;
  for (const auto& kv : n) {
    const std::string k = prefix.empty() ? kv.first.as<std::string>() : prefix + "." + kv.first.as<std::string>();
    out.insert(k);
    collectKeys(kv.second, k, out);
  }
}
// Joint maps list joints, not schema keys; the adaptive gain is an optional
// section (written only when enabled, documented as a comment).
std::set<std::string> schemaOnly(const std::set<std::string>& keys) {
  std::set<std::string> out;
  for (const auto& k : keys)
    if (k.rfind("initial_q.", 0) != 0 && k.rfind("encoders.bias.", 0) != 0 && k.rfind("hand.adaptive_gain", 0) != 0)
      out.insert(k);
  return out;
}
}  // namespace

TEST(Scenario, ReaderWriterAndReferenceNameTheSameKeys) {
  const std::set<std::string> read = schemaOnly(scenarioKeys());
  std::set<std::string> written, documented;
  collectKeys(YAML::Load(toYaml(parseScenario("name: x\n", fakeFile()))), "", written);
  collectKeys(YAML::LoadFile(std::string(kSourceDir) + "/scenarios/reference.yaml"), "", documented);
  written = schemaOnly(written);
  documented = schemaOnly(documented);
  EXPECT_EQ(read, written);
  EXPECT_EQ(read, documented);
  EXPECT_GT(read.size(), 40u);
}

// --set KEY=VALUE overrides: applied over the file, validated as the file is,
// and an invalid one is reported as the argument, not as a line of the file.
namespace {
std::filesystem::path pregrasp() { return std::filesystem::path(kSourceDir) / "scenarios" / "pregrasp.yaml"; }
std::string overrideError(const std::vector<std::string>& sets) {
  try {
    loadScenario(pregrasp(), sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}
}  // namespace

TEST(Scenario, OverridesChangeOnlyTheKeysTheyName) {
  const Scenario base = loadScenario(pregrasp());
  const Scenario s = loadScenario(pregrasp(), {"hand.projector=classical", "encoders.bias={arm_right_1: 0.05}",
                                               "object.position=[0.4, -0.06, 1.08]", "hand.lambda=0.3"});
  EXPECT_EQ(s.hand.params.projector.type, ProjectorType::Classical);
  EXPECT_EQ(s.hand.params.gain.lambda, 0.3);
  EXPECT_EQ(s.encoderBias()[reemJointIndex("arm_right_1")], 0.05);
  EXPECT_EQ(s.object_position, Vec3(0.4, -0.06, 1.08));
  // Everything else as in the file.
  Scenario t = s;
  t.hand = base.hand;
  t.encoders = base.encoders;
  t.object_position = base.object_position;
  EXPECT_EQ(toYaml(t), toYaml(base));
  // Later overrides win; the overridden keys no longer point at file lines.
  EXPECT_EQ(loadScenario(pregrasp(), {"hand.lambda=0.3", "hand.lambda=0.4"}).hand.params.gain.lambda, 0.4);
  EXPECT_EQ(s.errorAt("hand.lambda", "x").file(), "--set hand.lambda=0.3");
  EXPECT_EQ(s.errorAt("name", "x").file(), pregrasp().string());
}

TEST(Scenario, InvalidOverridesNameTheArgument) {
  EXPECT_NE(overrideError({"hand.lambda=-1"}).find("--set hand.lambda=-1: key 'hand.lambda'"), std::string::npos);
  EXPECT_NE(overrideError({"hand.lamda=0.3"}).find("--set hand.lamda=0.3: key 'hand.lamda': unknown key"),
            std::string::npos);
  EXPECT_NE(overrideError({"hand.lambda"}).find("expected KEY=VALUE"), std::string::npos);
  EXPECT_NE(overrideError({"hand..lambda=1"}).find("empty key part"), std::string::npos);
  EXPECT_NE(overrideError({"object.position=[0.1, 0.2"}).find("not YAML"), std::string::npos);
  EXPECT_NE(overrideError({"hand.lambda=0.3", "gaze.feed_forward=arm"}).find("--set gaze.feed_forward=arm"),
            std::string::npos);
  EXPECT_NE(overrideError({"name.x=1"}).find("not a mapping"), std::string::npos);
}

TEST(Scenario, AnUnknownKeySuggestsTheNearestKnownOne) {
  const auto error = [](const std::string& yaml) {
    try {
      (void)parseScenario(yaml, fs::path(kSourceDir) / "scenarios" / "x.yaml");
    } catch (const InputError& e) {
      return std::make_pair(std::string(e.what()), e.line());
    }
    return std::make_pair(std::string(), 0);
  };
  const auto [typo, line] = error("name: x\nhand:\n  lamda: 0.3\n");
  EXPECT_NE(typo.find("key 'hand.lamda': unknown key (did you mean 'lambda'?)"), std::string::npos) << typo;
  EXPECT_EQ(line, 3);
  const auto [far, far_line] = error("name: x\ncamera:\n  zzzzzzzz: 1\n");
  EXPECT_NE(far.find("unknown key"), std::string::npos) << far;
  EXPECT_EQ(far.find("did you mean"), std::string::npos) << far;  // nothing near: no guess
}

TEST(Scenario, TheResolvedYamlPrintsEachNumberAsItsShortestExactText) {
  const Scenario s = parseScenario("name: x\nhand:\n  lambda: 0.3\nobject:\n  position: [0.38, -0.05, 1.08]\n",
                                   fs::path(kSourceDir) / "scenarios" / "x.yaml");
  const std::string y = toYaml(s);
  EXPECT_NE(y.find("lambda: 0.3\n"), std::string::npos);
  EXPECT_NE(y.find("position: [0.38, -0.05, 1.08]"), std::string::npos);
  EXPECT_EQ(y.find("0.29999999999999999"), std::string::npos);
  // Exact: the text reads back to the same doubles (ResolvedYamlReadsBackToTheSameScenario for every key).
  EXPECT_EQ(parseScenario(y, s.file).hand.params.gain.lambda, 0.3);
}

TEST(Scenario, ADefaultModelIsTheDataDirectorysFromAScenarioElsewhere) {
  const fs::path dir = fs::temp_directory_path() / ("reemvs_model_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const Scenario s = parseScenario("name: elsewhere\n", dir / "mine.yaml");
  EXPECT_TRUE(fs::exists(s.modelPath())) << s.modelPath();
  EXPECT_EQ(s.modelPath().filename(), "scene_pregrasp.xml");
  // A model the scenario names is taken as named: not found is reported at its key, with the path.
  try {
    (void)parseScenario("name: elsewhere\nmodel: ../models/scene_pregrasp.xml\n", dir / "mine.yaml");
    FAIL() << "a named model that does not exist was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "model");
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find((dir / "../models/scene_pregrasp.xml").string()), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}
