#include "reemvs/run/scene.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "reemvs/core/errors.hpp"

namespace reemvs {

namespace {

std::string markerMaterial(int id) { return "aruco_" + std::to_string(id); }

// The group the slots' geoms are drawn in once used (mjvOption's default shows 0-2).
constexpr int kDrawnGroup = 0;
// m: the plate's half thickness, and its lift above the top face (no z-fighting).
constexpr double kPlateHalfThicknessM = 0.001;

// The materials each appearance key colours.
struct Coloured {
  const char* key;
  const Vec3 AppearanceConfig::*colour;
  std::vector<const char*> materials;
};
const std::vector<Coloured>& colouredMaterials() {
  static const std::vector<Coloured> c = {{"appearance.table_colour", &AppearanceConfig::table_colour, {"wood"}},
                                          {"appearance.object_colour", &AppearanceConfig::object_colour, {"can"}},
                                          {"appearance.floor_colour", &AppearanceConfig::floor_colour,
                                           {"floor_light", "floor_dark"}}};
  return c;
}

// The side of the square plate a top face holds: a box's shorter side, the
// square inscribed in a cylinder's disc.
double plateSide(const Distractor& d) {
  return d.shape == DistractorShape::Box ? std::min(d.size_m.x(), d.size_m.y()) : d.size_m.x() / std::sqrt(2.0);
}

}  // namespace

std::string distractorSlotName(int k) { return "distractor_" + std::to_string(k + 1); }

int distractorSlots(const mjModel& m) {
  int k = 0;
  while (mj_name2id(&m, mjOBJ_BODY, distractorSlotName(k).c_str()) >= 0) ++k;
  return k;
}

void checkSceneAgainstModel(const Scenario& s, const mjModel& m) {
  const int slots = distractorSlots(m);
  if (static_cast<int>(s.distractors.size()) > slots)
    throw s.errorAt("distractors", std::to_string(s.distractors.size()) + " distractors, but the model has " +
                                       std::to_string(slots) + " slots (bodies distractor_1 .. distractor_" +
                                       std::to_string(slots) + ", " + s.modelPath().string() + ")");
  for (size_t i = 0; i < s.distractors.size(); ++i) {
    const std::string key = "distractors[" + std::to_string(i) + "]";
    const int k = static_cast<int>(i);
    const int body = mj_name2id(&m, mjOBJ_BODY, distractorSlotName(k).c_str());
    if (m.body_mocapid[body] < 0) throw s.errorAt(key, "the model's " + distractorSlotName(k) + " is not a mocap body");
    for (const char* part : {"_shape", "_plate"})
      if (mj_name2id(&m, mjOBJ_GEOM, (distractorSlotName(k) + part).c_str()) < 0)
        throw s.errorAt(key, "the model has no geom " + distractorSlotName(k) + part + " (" + s.modelPath().string() + ")");
    const int id = s.distractors[i].marker_id;
    if (id >= 0 && mj_name2id(&m, mjOBJ_MATERIAL, markerMaterial(id).c_str()) < 0) {
      std::string have;
      for (int t = 0; t < m.nmat; ++t) {
        const std::string name = mj_id2name(&m, mjOBJ_MATERIAL, t) ? mj_id2name(&m, mjOBJ_MATERIAL, t) : "";
        if (name.rfind("aruco_", 0) == 0) have += (have.empty() ? "" : ", ") + name.substr(6);
      }
      throw s.errorAt(key + ".marker_id", "the model has no material " + markerMaterial(id) +
                                              " (the marker's texture; it has: " + have +
                                              "); add one made by reemvs_make_markers");
    }
  }
  // turn_deg turns a light's position and direction as world coordinates: lights on the world body only.
  if (s.lighting.turn_deg != 0.0)
    for (int i = 0; i < m.nlight; ++i)
      if (m.light_bodyid[i] != 0) {
        const char* name = mj_id2name(&m, mjOBJ_LIGHT, i);
        throw s.errorAt("lighting.turn_deg", "light '" + std::string(name ? name : std::to_string(i)) +
                                                 "' is on a body, not the world: only the world's lights can be turned (" +
                                                 s.modelPath().string() + ")");
      }
  for (const Coloured& c : colouredMaterials())
    if (s.appearance.*c.colour != Vec3::Ones())
      for (const char* mat : c.materials)
        if (mj_name2id(&m, mjOBJ_MATERIAL, mat) < 0)
          throw s.errorAt(c.key, std::string("the model has no material '") + mat + "' to colour (" +
                                     s.modelPath().string() + ")");
}

void dressScene(mjModel& m, const Scenario& s) {
  for (const Coloured& c : colouredMaterials()) {
    const Vec3& scale = s.appearance.*c.colour;
    if (scale == Vec3::Ones()) continue;
    for (const char* mat : c.materials) {
      float* rgba = m.mat_rgba + 4 * requireId(m, mjOBJ_MATERIAL, mat);
      for (int ch = 0; ch < 3; ++ch) rgba[ch] = std::min(1.0f, static_cast<float>(rgba[ch] * scale[ch]));
    }
  }
  const LightingConfig& l = s.lighting;
  if (l.turn_deg != 0.0) {
    // About the vertical through the object: the same light from another side.
    const Mat3 R = Eigen::AngleAxisd(l.turn_deg * M_PI / 180.0, Vec3::UnitZ()).toRotationMatrix();
    const Vec3 axis(s.object_position.x(), s.object_position.y(), 0.0);
    for (int i = 0; i < m.nlight; ++i) {
      Eigen::Map<Eigen::Matrix<mjtNum, 3, 1>> pos(m.light_pos + 3 * i), dir(m.light_dir + 3 * i);
      pos = axis + R * (Vec3(pos) - axis);
      dir = R * Vec3(dir);
    }
  }
  for (int i = l.count; i < m.nlight; ++i) m.light_active[i] = 0;

  for (size_t i = 0; i < s.distractors.size(); ++i) {
    const Distractor& d = s.distractors[i];
    const int k = static_cast<int>(i);
    const int shape = requireId(m, mjOBJ_GEOM, distractorSlotName(k) + "_shape");
    const int plate = requireId(m, mjOBJ_GEOM, distractorSlotName(k) + "_plate");
    const Vec3 half = d.size_m / 2;
    m.geom_type[shape] = d.shape == DistractorShape::Box ? mjGEOM_BOX : mjGEOM_CYLINDER;
    if (d.shape == DistractorShape::Box) {
      for (int c = 0; c < 3; ++c) m.geom_size[3 * shape + c] = half[c];
      m.geom_rbound[shape] = half.norm();
    } else {
      m.geom_size[3 * shape] = half.x(), m.geom_size[3 * shape + 1] = half.z(), m.geom_size[3 * shape + 2] = 0;
      m.geom_rbound[shape] = std::hypot(half.x(), half.z());
    }
    m.geom_pos[3 * shape] = 0, m.geom_pos[3 * shape + 1] = 0, m.geom_pos[3 * shape + 2] = half.z();
    for (int c = 0; c < 3; ++c) m.geom_rgba[4 * shape + c] = static_cast<float>(d.colour[c]);
    m.geom_rgba[4 * shape + 3] = 1.0f;
    m.geom_group[shape] = kDrawnGroup;
    if (d.marker_id >= 0) {
      const double side = plateSide(d) / 2;
      m.geom_size[3 * plate] = side, m.geom_size[3 * plate + 1] = side, m.geom_size[3 * plate + 2] = kPlateHalfThicknessM;
      m.geom_rbound[plate] = std::sqrt(2 * side * side + kPlateHalfThicknessM * kPlateHalfThicknessM);
      m.geom_pos[3 * plate] = 0, m.geom_pos[3 * plate + 1] = 0, m.geom_pos[3 * plate + 2] = d.size_m.z() + kPlateHalfThicknessM;
      m.geom_matid[plate] = requireId(m, mjOBJ_MATERIAL, markerMaterial(d.marker_id));
      m.geom_group[plate] = kDrawnGroup;
    }
  }
}

std::vector<MocapPresence> distractorSchedule(const mjModel& m, const Scenario& s) {
  std::vector<MocapPresence> out;
  for (size_t i = 0; i < s.distractors.size(); ++i) {
    const Distractor& d = s.distractors[i];
    MocapPresence p;
    p.mocap = m.body_mocapid[requireId(m, mjOBJ_BODY, distractorSlotName(static_cast<int>(i)))];
    p.pose = makePose(Eigen::AngleAxisd(d.yaw_deg * M_PI / 180.0, Vec3::UnitZ()).toRotationMatrix(), d.position);
    p.from_s = d.from_s, p.until_s = d.until_s;
    out.push_back(p);
  }
  return out;
}

}  // namespace reemvs
