// Hostile scenario and campaign input: every one refused with an
// InputError that names the file, the key and the line; and a seeded fuzzer
// over mutations of the shipped scenarios: no crash, no other exception.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>

#include "reemvs/campaign/campaign.hpp"
#include "reemvs/core/errors.hpp"
#include "reemvs/core/rng.hpp"
#include "reemvs/core/source_dir.hpp"
#include "reemvs/run/runner.hpp"
#include "reemvs/scenario/scenario.hpp"
#include "reemvs/scenario/yaml_input.hpp"
#include "reemvs/sim/mujoco.hpp"

using namespace reemvs;
namespace fs = std::filesystem;

namespace {
// A reader that runs away on hostile input (yaml-cpp 0.7's LoadAll did, on
// ",\n...": 19 GB in two minutes) must fail this test, not the machine: the
// test process gets at most this much address space (not under ASan, which
// reserves terabytes of shadow address space).
constexpr rlim_t kAddressSpaceLimit = rlim_t{4} << 30;
#ifndef __SANITIZE_ADDRESS__
const bool kLimited = [] {
  const rlimit r{kAddressSpaceLimit, kAddressSpaceLimit};
  return setrlimit(RLIMIT_AS, &r) == 0;
}();
#endif

fs::path fakeFile() { return fs::path(kSourceDir) / "scenarios" / "hostile.yaml"; }

struct Hostile {
  const char* name;
  std::string yaml;
  const char* key;  // expected key path ("" when the error is the file's as a whole)
  int line;         // 0: not checked
};
class HostileScenario : public ::testing::TestWithParam<Hostile> {};
}  // namespace

TEST_P(HostileScenario, IsRefusedWithFileKeyAndLine) {
  const Hostile& h = GetParam();
  try {
    parseScenario(h.yaml, fakeFile());
    FAIL() << h.name << ": accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), fakeFile().string()) << e.what();
    EXPECT_EQ(e.key(), h.key) << e.what();
    if (h.line) {
      EXPECT_EQ(e.line(), h.line) << e.what();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Issue, HostileScenario,
    ::testing::Values(
        Hostile{"comma_first_line", ",\nno_such_key: 1\ntimestep_s: -5\n", "", 0},
        Hostile{"document_end_first", "...\nno_such_key: 1\ntimestep_s: -5\n", "", 0},
        Hostile{"second_document", "name: a\n---\nname: b\n", "", 2},
        Hostile{"duplicate_key", "hand: {lambda: 0.2}\nhand: {lambda: -5}\n", "hand", 2},
        Hostile{"duplicate_nested_key", "hand:\n  lambda: 0.2\n  lambda: 0.3\n", "hand.lambda", 3},
        Hostile{"duplicate_joint", "initial_q:\n  head_1: 0.1\n  head_1: 0.2\n", "initial_q.head_1", 3},
        Hostile{"sequence_key", "? [a, b]\n: 1\n", "", 1},
        Hostile{"mapping_key_in_joint_map", "initial_q: {{x: 1}: 0.3}\n", "initial_q", 1},
        Hostile{"non_utf8_name", "name: \"\\xff\\xfe\"\n", "name", 1},
        Hostile{"name_dotdot", "name: ..\n", "name", 1},
        Hostile{"name_escapes", "name: ../../x\n", "name", 1},
        Hostile{"name_empty", "name: ''\n", "name", 1},
        Hostile{"name_slash", "name: a/b\n", "name", 1},
        Hostile{"duration_huge", "stop: {duration_s: 1e308}\n", "stop.duration_s", 1},
        Hostile{"timestep_tiny", "timestep_s: 1e-300\n", "timestep_s", 1},
        Hostile{"latency_huge", "camera: {latency_s: 1e308}\n", "camera.latency_s", 1},
        Hostile{"latency_1000", "camera: {latency_s: 1000}\n", "camera.latency_s", 1},
        Hostile{"control_rate_tiny", "control: {rate_hz: 1e-300}\n", "control.rate_hz", 1},
        Hostile{"seed_overflow", "seed: 99999999999999999999\n", "seed", 1},
        Hostile{"initial_q_huge", "initial_q: {arm_right_1: 1e308}\n", "initial_q.arm_right_1", 1},
        Hostile{"object_far", "object: {position: [1e308, 0, 1]}\n", "object.position", 1},
        Hostile{"yaw_huge", "object: {yaw_deg: 1e308}\n", "object.yaw_deg", 1},
        Hostile{"goal_far", "goal: {translation: [1e160, 0, 0]}\n", "goal.translation", 1},
        Hostile{"gaze_desired_huge", "gaze: {desired: [1e308, 0]}\n", "gaze.desired", 1},
        Hostile{"gaze_gain_huge", "gaze: {lambda: 1e300, max_velocity: 1e300}\n", "gaze.lambda", 1},
        Hostile{"nan", "hand: {lambda: .nan}\n", "hand.lambda", 1},
        Hostile{"inf", "hand: {max_velocity: .inf}\n", "hand.max_velocity", 1}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Hardening, TooManyEventsAreRefused) {
  std::string y = "events:\n";
  for (int i = 0; i < 1001; ++i) y += "  - {marker: hand, start_s: 1, end_s: 2}\n";
  EXPECT_THROW(parseScenario(y, fakeFile()), InputError);
}

TEST(Hardening, AnEmptyFileIsEveryDefaultNamedAfterTheFile) {
  const Scenario s = parseScenario("", fakeFile());
  EXPECT_EQ(s.name, "hostile");
  EXPECT_EQ(toYaml(s), toYaml(parseScenario("name: hostile\n", fakeFile())));
}

TEST(Hardening, ADirectoryOrAHugeFileIsNotAScenario) {
  EXPECT_THROW(loadScenario(fs::path(kSourceDir) / "scenarios"), InputError);
  const fs::path big = fs::temp_directory_path() / ("reemvs_big_" + std::to_string(::getpid()) + ".yaml");
  {
    std::ofstream f(big);
    f << "name: big\n";
    for (int i = 0; i < 120000; ++i) f << "# padding line " << i << "\n";
  }
  EXPECT_THROW(loadScenario(big), InputError);
  fs::remove(big);
}

TEST(Hardening, ANonScalarKeyInAnOverrideNamesTheArgument) {
  try {
    loadScenario(fs::path(kSourceDir) / "scenarios" / "pregrasp.yaml", {"initial_q={[a]: 1}"});
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "--set initial_q={[a]: 1}") << e.what();
  }
}

// --- what the model must give (one check for `check` and `run`) ----------------
namespace {
// The shipped models copied, with `edit` applied to one file's text.
fs::path editedModels(const std::string& file, const std::function<void(std::string&)>& edit, const std::string& tag) {
  const fs::path dir = fs::temp_directory_path() / ("reemvs_models_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy(fs::path(kSourceDir) / "models", dir / "models", fs::copy_options::recursive);
  std::ifstream in(dir / "models" / file);
  std::stringstream ss;
  ss << in.rdbuf();
  in.close();
  std::string text = ss.str();
  edit(text);
  std::ofstream(dir / "models" / file) << text;
  return dir;
}
void replaceOnce(std::string& s, const std::string& a, const std::string& b) {
  const size_t at = s.find(a);
  ASSERT_NE(at, std::string::npos) << a;
  s.replace(at, a.size(), b);
}
std::string modelError(const fs::path& dir, bool video = false) {
  const fs::path scene = dir / "models" / "scene_pregrasp.xml";
  const Scenario s = parseScenario("name: m\nmodel: " + scene.string() + "\n", fakeFile());
  try {
    checkScenarioAgainstModel(s, *loadModel(scene), video);
  } catch (const InputError& e) {
    fs::remove_all(dir);
    return e.key() + ": " + e.detail();
  } catch (const std::exception& e) {
    fs::remove_all(dir);
    return std::string("other exception: ") + e.what();
  }
  fs::remove_all(dir);
  return "accepted";
}
}  // namespace

TEST(Hardening, TheModelCheckRefusesWhatARunCannotUse) {
  EXPECT_EQ(modelError(editedModels("scene_pregrasp.xml", [](std::string&) {}, "same")), "accepted");
  EXPECT_NE(modelError(editedModels("reem_upper_body.xml", [](std::string& t) {
              replaceOnce(t, "joint name=\"arm_right_7\"", "joint name=\"arm_right_7x\"");
              replaceOnce(t, "joint=\"arm_right_7\"", "joint=\"arm_right_7x\"");
            }, "joint")).find("model: "), std::string::npos);
  EXPECT_NE(modelError(editedModels("reem_upper_body.xml", [](std::string& t) {
              replaceOnce(t, "name=\"velocity_limit/arm_right_7\"", "name=\"velocity_limit/arm_right_7x\"");
            }, "velocity")).find("velocity_limit/arm_right_7"), std::string::npos);
  EXPECT_NE(modelError(editedModels("scene_pregrasp.xml", [](std::string& t) { replaceOnce(t, "mocap=\"true\"", ""); }, "mocap"))
                .find("mocap body named 'object'"), std::string::npos);
  // The hand plate showing the object's marker.
  const fs::path swapped = editedModels("scene_pregrasp.xml", [](std::string&) {}, "texture");
  fs::copy_file(swapped / "models" / "markers" / "aruco_26.png", swapped / "models" / "markers" / "aruco_582.png",
                fs::copy_options::overwrite_existing);
  EXPECT_NE(modelError(swapped).find("shows marker 26, not marker 582"), std::string::npos);
  EXPECT_NE(modelError(editedModels("scene_pregrasp.xml", [](std::string& t) {
              replaceOnce(t, "name=\"external_camera\"", "name=\"other_camera\"");
            }, "video"), true).find("external_camera"), std::string::npos);
}

TEST(Hardening, AStartOutsideTheJointRangeIsRefusedAtCheck) {
  const Scenario s = parseScenario("name: m\ninitial_q: {arm_right_4: 3.0}\n", fakeFile());
  try {
    checkScenarioAgainstModel(s, *loadModel(s.modelPath()));
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "initial_q.arm_right_4") << e.what();
    EXPECT_EQ(e.line(), 2) << e.what();
  }
}

// --- the fuzzer ----------------------------------------------------------------
// Seeded mutations of every shipped scenario: each mutant is accepted (and its
// resolved YAML reads back to itself) or refused with an InputError naming
// this file; never another exception, a crash or a hang (ctest's timeout).
constexpr int kMutants = 2000;

namespace {
std::string mutate(const std::string& text, Rng& rng) {
  static const char* kTokens[] = {"1e308", "-1e308", ".nan", ".inf", "-1", "0", "1e-300", "99999999999999999999", "[", "]",
                                  "{", "}", "? [a, b]", ",", "...", "---", "\"\\xff\"", "''", "..", "[1, 2, 3, 4, 5]",
                                  "{x: 1}", "true", "&a", "*a", "!!binary", "|", ">", "#", ":", "- -"};
  std::vector<std::string> lines;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) lines.push_back(l);
  const auto pick = [&](size_t n) { return n ? std::min(n - 1, static_cast<size_t>(rng.uniform() * n)) : 0; };
  const int edits = 1 + static_cast<int>(rng.uniform() * 3);
  for (int e = 0; e < edits && !lines.empty(); ++e) {
    const size_t i = pick(lines.size());
    switch (static_cast<int>(rng.uniform() * 7)) {
      case 0: lines.erase(lines.begin() + static_cast<long>(i)); break;
      case 1: lines.insert(lines.begin() + static_cast<long>(i), lines[i]); break;  // a duplicate key
      case 2: std::swap(lines[i], lines[pick(lines.size())]); break;
      case 3: {  // a value replaced
        const size_t colon = lines[i].find(':');
        if (colon != std::string::npos) lines[i] = lines[i].substr(0, colon + 1) + " " + kTokens[pick(std::size(kTokens))];
        break;
      }
      case 4: lines[i] = std::string(pick(6), ' ') + lines[i]; break;  // indentation
      case 5: lines[i].insert(pick(lines[i].size() + 1), kTokens[pick(std::size(kTokens))]); break;
      default: lines[i] = lines[i].substr(0, pick(lines[i].size() + 1)); break;  // truncated
    }
  }
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}
}  // namespace

TEST(Hardening, FuzzedScenariosAreAcceptedOrRefusedNeverWorse) {
  std::vector<std::string> bases;
  for (const auto& e : fs::directory_iterator(fs::path(kSourceDir) / "scenarios"))
    if (e.path().extension() == ".yaml") {
      std::ifstream f(e.path());
      std::stringstream ss;
      ss << f.rdbuf();
      bases.push_back(ss.str());
    }
  ASSERT_GE(bases.size(), 6u);
  Rng rng(2026, 0);
  int accepted = 0, refused = 0;
  for (int i = 0; i < kMutants; ++i) {
    const std::string m = mutate(bases[static_cast<size_t>(i) % bases.size()], rng);
    try {
      const Scenario s = parseScenario(m, fakeFile());
      const std::string y = toYaml(s);
      EXPECT_EQ(toYaml(parseScenario(y, fakeFile())), y) << "mutant " << i << ":\n" << m;
      ++accepted;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), fakeFile().string()) << "mutant " << i << ": " << e.what();
      ++refused;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "mutant " << i << " threw " << e.what() << ":\n" << m;
    }
  }
  std::printf("%d mutants: %d accepted, %d refused\n", kMutants, accepted, refused);
  EXPECT_GT(refused, kMutants / 4);  // the mutations do reach the checks
}

// Seeded mutations of every shipped campaign file, as above: each mutant is
// accepted (and its draws made, the first one resolved to a scenario) or
// refused with an InputError naming the campaign or its base scenario; never
// another exception, a crash or a hang.
constexpr int kCampaignMutants = 1000;

TEST(Hardening, FuzzedCampaignsAreAcceptedOrRefusedNeverWorse) {
  const fs::path dir = fs::path(kSourceDir) / "scenarios" / "campaigns";
  std::vector<std::string> bases;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".yaml") {
      std::ifstream f(e.path());
      std::stringstream ss;
      ss << f.rdbuf();
      bases.push_back(ss.str());
    }
  ASSERT_GE(bases.size(), 2u);
  // Named as if beside the shipped campaigns, so that their relative bases resolve.
  const fs::path file = dir / "fuzzed_campaign.yaml";
  const std::string base_file = (fs::path(kSourceDir) / "scenarios" / "pregrasp.yaml").lexically_normal().string();
  Rng rng(2027, 0);
  int accepted = 0, refused = 0;
  for (int i = 0; i < kCampaignMutants; ++i) {
    const std::string m = mutate(bases[static_cast<size_t>(i) % bases.size()], rng);
    try {
      const Campaign c = parseCampaign(m, file);
      const std::vector<Draw> draws = makeDraws(c);
      EXPECT_LE(static_cast<long>(draws.size()), kMaxCampaignRuns) << "mutant " << i;
      ASSERT_FALSE(draws.empty()) << "mutant " << i;
      try {
        (void)drawScenario(c, draws.front(), {});
      } catch (const InputError& e) {
        EXPECT_EQ(e.file(), file.string()) << "mutant " << i << ": " << e.what();  // a drawn value out of range
      }
      ++accepted;
    } catch (const InputError& e) {
      EXPECT_TRUE(e.file() == file.string() || fs::path(e.file()).lexically_normal().string() == base_file)
          << "mutant " << i << ": " << e.what();
      ++refused;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "mutant " << i << " threw " << e.what() << ":\n" << m;
    }
  }
  std::printf("%d campaign mutants: %d accepted, %d refused\n", kCampaignMutants, accepted, refused);
  EXPECT_GT(refused, kCampaignMutants / 4);  // the mutations do reach the checks
  EXPECT_GT(accepted, kCampaignMutants / 20);  // and some stay valid campaigns, whose draws are made
}

// YAML 1.2's line breaks: CR LF, LF and a lone CR each end a line, in both
// readers (yaml-cpp 0.7 alone took "# comment\rkey: 1" as one comment line).
TEST(Hardening, EveryYamlLineBreakEndsALine) {
  for (const char* br : {"\r", "\r\n", "\n"}) {
    const std::string text = std::string("# a comment") + br + "nosuch_key: 1" + br;
    try {
      (void)parseScenario(text, fakeFile());
      ADD_FAILURE() << "the key after the comment was hidden";
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), "nosuch_key") << e.what();
      EXPECT_EQ(e.line(), 2) << e.what();
    }
  }
  const std::string campaign = std::string("# c\rbase: ../pregrasp.yaml\rdraws: 2\rnosuch: 1\r");
  try {
    (void)parseCampaign(campaign, fs::path(kSourceDir) / "scenarios" / "campaigns" / "cr.yaml");
    ADD_FAILURE() << "the campaign's keys after a lone CR were hidden";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "nosuch") << e.what();
    EXPECT_EQ(e.line(), 4) << e.what();
  }
  EXPECT_EQ(normaliseLineBreaks("a\rb\r\nc\nd\r"), "a\nb\nc\nd\n");
}

// Campaign names become directory names (<name>_<id>): refused at parse time
// unless one safe path component with room for the id.
TEST(Hardening, CampaignNamesAreCheckedWhenRead) {
  const fs::path file = fs::path(kSourceDir) / "scenarios" / "campaigns" / "named.yaml";
  for (const std::string& name : {std::string("a b"), std::string(300, 'x'), std::string("\"a\\nb\""), std::string("\"\\xff\""),
                                  std::string("..")}) {
    try {
      (void)parseCampaign("name: " + name + "\nbase: ../pregrasp.yaml\ndraws: 2\n", file);
      ADD_FAILURE() << "name " << name << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), "name") << e.what();
      EXPECT_EQ(e.line(), 1) << e.what();
    }
  }
  EXPECT_EQ(parseCampaign("name: ok_name-1.2\nbase: ../pregrasp.yaml\ndraws: 2\n", file).name, "ok_name-1.2");
}

// The design's size is bounded before a draw is made: draws alone, and the
// grid's cells times draws.
TEST(Hardening, CampaignSizeIsBoundedBeforeDrawing) {
  const fs::path file = fs::path(kSourceDir) / "scenarios" / "campaigns" / "big.yaml";
  const auto refusedAt = [&](const std::string& yaml) {
    try {
      (void)parseCampaign(yaml, file);
    } catch (const InputError& e) {
      return e.key() + ":" + std::to_string(e.line());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refusedAt("base: ../pregrasp.yaml\ndraws: 1000000\n"), "draws:2");
  std::string grid = "base: ../pregrasp.yaml\ndraws: 1000\nfactors:\n";
  grid += "  hand.lambda: {grid: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]}\n";
  grid += "  gaze.lambda: {grid: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]}\n";
  grid += "  encoders.noise_std: {grid: [0, 0.001]}\n";
  EXPECT_EQ(refusedAt(grid), "factors.encoders.noise_std:6");
  EXPECT_EQ(refusedAt("base: ../pregrasp.yaml\ndraws: 2\nfactors:\n  name: {choice: [a, b]}\n"), "factors.name:4");
  EXPECT_EQ(refusedAt("base: ../pregrasp.yaml\ndraws: 2\nset:\n  seed: 5\n"), "set.seed:4");
}
