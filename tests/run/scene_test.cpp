// The scene's clutter and appearance (run/scene.hpp): distractors in the
// model's slots, parsed and checked with the key and line of a wrong one,
// placed only over their presence; colours and lights; a scenario that sets
// none of them leaves the model as it was.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "reemvs/core/source_dir.hpp"
#include "reemvs/run/runner.hpp"
#include "reemvs/run/scene.hpp"
#include "reemvs/scenario/scenario.hpp"
#include "reemvs/sim/world.hpp"

using namespace reemvs;

namespace {

const std::filesystem::path kScenarioFile = std::filesystem::path(kSourceDir) / "scenarios" / "scene_test.yaml";

Scenario parse(const std::string& yaml) { return parseScenario(yaml, kScenarioFile); }

// The error parsing (or checking against the model) gives, as "key:line: what".
std::string errorOf(const std::string& yaml, bool against_model = false) {
  try {
    const Scenario s = parse(yaml);
    if (against_model) checkScenarioAgainstModel(s, *loadScenarioModel(s));
  } catch (const InputError& e) {
    return e.key() + ":" + std::to_string(e.line()) + ": " + e.detail();
  }
  return "";
}

int geom(const mjModel& m, const std::string& name) { return requireId(m, mjOBJ_GEOM, name); }

}  // namespace

TEST(Scene, ABadDistractorIsRefusedWithItsKeyAndLine) {
  const std::string head = "model: ../models/scene_pregrasp.xml\ndistractors:\n  - shape: box\n";
  EXPECT_EQ(errorOf("distractors:\n  - shape: cylinder\n    size_m: [0.07, 0.08, 0.2]\n").substr(0, 23),
            "distractors[0].size_m:3");
  EXPECT_NE(errorOf(head + "    marker_id: 26\n").find("distractors[0].marker_id:4: the object's and the hand's ids"),
            std::string::npos);
  EXPECT_NE(errorOf(head + "    from_s: 3\n    until_s: 2\n").find("until_s must exceed from_s"), std::string::npos);
  EXPECT_NE(errorOf(head + "    colour: [0.5, 2, 0]\n").find("distractors[0].colour:4: out of range"), std::string::npos);
  EXPECT_NE(errorOf(head + "    positon: [0.4, 0, 0.85]\n").find("did you mean 'position'"), std::string::npos);
  // Against the model: a marker without its texture, more distractors than slots.
  EXPECT_NE(errorOf(head + "    marker_id: 999\n", true).find("distractors[0].marker_id:4: the model has no material aruco_999"),
            std::string::npos);
  std::string five = "distractors:\n";
  for (int i = 0; i < 5; ++i) five += "  - {shape: box}\n";
  EXPECT_NE(errorOf(five, true).find("distractors:1: 5 distractors, but the model has 4 slots"), std::string::npos)
      << errorOf(five, true);
  EXPECT_EQ(errorOf(five.substr(0, five.size() - 17), true), "");
}

TEST(Scene, AScenarioWithoutClutterLeavesTheModelAsItWas) {
  const Scenario s = parse("perception: {hand_markers: plate}\n");  // the set's plates shown would differ
  const ModelPtr compiled = loadScenarioModel(s);
  const ModelPtr m = trueWorldModel(*compiled, s);
  for (int g = 0; g < m->ngeom; ++g) {
    EXPECT_EQ(m->geom_group[g], compiled->geom_group[g]) << g;
    EXPECT_EQ(m->geom_type[g], compiled->geom_type[g]) << g;
    for (int c = 0; c < 3; ++c) EXPECT_EQ(m->geom_size[3 * g + c], compiled->geom_size[3 * g + c]) << g;
  }
  for (int i = 0; i < 4 * m->nmat; ++i) EXPECT_EQ(m->mat_rgba[i], compiled->mat_rgba[i]);
  for (int i = 0; i < m->nlight; ++i) {
    EXPECT_EQ(m->light_active[i], 1);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(m->light_pos[3 * i + c], compiled->light_pos[3 * i + c]);
  }
  // The slots are parked beyond the far plane and hidden.
  World w(m);
  w.setMocapSchedule(distractorSchedule(*m, s));
  w.reset(s.initialQ());
  EXPECT_EQ(distractorSlots(*m), 4);
  EXPECT_EQ(w.bodyWorldPose(requireId(*m, mjOBJ_BODY, "distractor_1")).translation(), kParkedPosition);
  EXPECT_GE(m->geom_group[geom(*m, "distractor_1_shape")], 3);
}

TEST(Scene, DistractorsColoursAndLightsAreWhatTheScenarioSays) {
  const Scenario s = parse(
      "object: {position: [0.38, -0.05, 1.08]}\n"
      "lighting: {turn_deg: 90, count: 1}\n"
      "appearance: {table_colour: [0.5, 1, 2]}\n"
      "distractors:\n"
      "  - {shape: box, size_m: [0.1, 0.2, 0.3], position: [0.3, -0.3, 0.85], yaw_deg: 30, marker_id: 213}\n"
      "  - {shape: cylinder, size_m: [0.06, 0.06, 0.2], position: [0.4, 0.1, 0.85]}\n");
  const ModelPtr compiled = loadScenarioModel(s);
  const ModelPtr m = trueWorldModel(*compiled, s);
  const int box = geom(*m, "distractor_1_shape"), plate = geom(*m, "distractor_1_plate");
  const int cyl = geom(*m, "distractor_2_shape"), plate2 = geom(*m, "distractor_2_plate");
  EXPECT_EQ(m->geom_type[box], mjGEOM_BOX);
  EXPECT_DOUBLE_EQ(m->geom_size[3 * box + 1], 0.1);
  EXPECT_DOUBLE_EQ(m->geom_pos[3 * box + 2], 0.15);  // its base at the body's frame
  EXPECT_NEAR(m->geom_rbound[box], Vec3(0.05, 0.1, 0.15).norm(), 1e-12);
  EXPECT_EQ(m->geom_group[box], 0);
  EXPECT_EQ(m->geom_group[plate], 0);
  EXPECT_EQ(m->geom_matid[plate], requireId(*m, mjOBJ_MATERIAL, "aruco_213"));
  EXPECT_DOUBLE_EQ(m->geom_size[3 * plate], 0.05);  // the shorter side's half
  EXPECT_EQ(m->geom_type[cyl], mjGEOM_CYLINDER);
  EXPECT_DOUBLE_EQ(m->geom_size[3 * cyl], 0.03);
  EXPECT_DOUBLE_EQ(m->geom_size[3 * cyl + 1], 0.1);
  EXPECT_GE(m->geom_group[plate2], 3) << "no marker asked: the plate stays hidden";
  EXPECT_GE(m->geom_group[geom(*m, "distractor_3_shape")], 3);
  // The table's colour, clamped to 1.
  const float* wood = m->mat_rgba + 4 * requireId(*m, mjOBJ_MATERIAL, "wood");
  const float* wood0 = compiled->mat_rgba + 4 * requireId(*m, mjOBJ_MATERIAL, "wood");
  EXPECT_FLOAT_EQ(wood[0], wood0[0] * 0.5f);
  EXPECT_FLOAT_EQ(wood[2], std::min(1.0f, wood0[2] * 2.0f));
  // The lights: turned a quarter about the vertical through the object; only the first on.
  const Vec3 axis(0.38, -0.05, 0.0), p0(compiled->light_pos), p(m->light_pos);
  EXPECT_NEAR((p - axis).dot(p0 - axis) - (p0 - axis).z() * (p0 - axis).z(), 0.0, 1e-9);
  EXPECT_NEAR(p.z(), p0.z(), 1e-12);
  EXPECT_NEAR((p - axis).norm(), (p0 - axis).norm(), 1e-12);
  EXPECT_EQ(m->light_active[0], 1);
  for (int i = 1; i < m->nlight; ++i) EXPECT_EQ(m->light_active[i], 0);
}

TEST(Scene, ADistractorIsOnTheTableOnlyOverItsPresence) {
  const Scenario s = parse("distractors:\n  - {position: [0.3, -0.3, 0.85], yaw_deg: 90, from_s: 0.005, until_s: 0.010}\n");
  const ModelPtr m = trueWorldModel(*loadScenarioModel(s), s);
  World w(m);
  w.setMocapSchedule(distractorSchedule(*m, s));
  w.reset(s.initialQ());
  const int body = requireId(*m, mjOBJ_BODY, "distractor_1");
  std::vector<std::pair<double, bool>> seen;  // (time, on the table)
  for (int i = 0; i < 15; ++i) {
    const Pose p = w.bodyWorldPose(body);
    const bool here = (p.translation() - Vec3(0.3, -0.3, 0.85)).norm() < 1e-12;
    if (here) EXPECT_NEAR(p.linear()(1, 0), 1.0, 1e-12) << "turned 90 deg about z";
    else EXPECT_EQ(p.translation(), kParkedPosition);
    seen.emplace_back(w.time(), here);
    ASSERT_FALSE(w.step());
  }
  for (const auto& [t, here] : seen) EXPECT_EQ(here, t >= 0.005 - 1e-9 && t < 0.010 - 1e-9) << "t = " << t;
}
