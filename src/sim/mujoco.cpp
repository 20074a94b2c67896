#include "reemvs/sim/mujoco.hpp"

#include <array>
#include <atomic>
#include <fstream>
#include <mutex>
#include <sstream>
#include <unistd.h>

#include "reemvs/core/errors.hpp"

namespace reemvs {
namespace {

thread_local std::string t_last_warning;

void onMujocoError(const char* msg) { throw MujocoError(std::string("MuJoCo error: ") + msg); }
void onMujocoWarning(const char* msg) { t_last_warning = msg; }

const char* warningName(int i) {
  switch (i) {
    case mjWARN_INERTIA: return "inertia too small";
    case mjWARN_CONTACTFULL: return "contact buffer full";
    case mjWARN_CNSTRFULL: return "constraint buffer full";
    case mjWARN_VGEOMFULL: return "visual geom buffer full";
    case mjWARN_BADQPOS: return "bad qpos (simulation unstable)";
    case mjWARN_BADQVEL: return "bad qvel (simulation unstable)";
    case mjWARN_BADQACC: return "bad qacc (simulation unstable)";
    case mjWARN_BADCTRL: return "bad ctrl";
    default: return "warning";
  }
}

}  // namespace

void installMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = onMujocoError;
    mju_user_warning = onMujocoWarning;
  });
}

std::string takeMujocoWarning() {
  std::string w;
  w.swap(t_last_warning);
  return w;
}

ModelPtr loadModel(const std::filesystem::path& mjcf) {
  installMujocoHandlers();
  if (!std::filesystem::exists(mjcf)) throw ModelError(mjcf.string() + ": model file not found");
  char err[1024] = {0};
  mjModel* m = nullptr;
  try {
    m = mj_loadXML(mjcf.c_str(), nullptr, err, sizeof(err));
  } catch (const MujocoError& e) {
    throw ModelError(mjcf.string() + ": " + e.what());
  }
  if (!m) throw ModelError(mjcf.string() + ": " + err);
  if (err[0] != '\0') {
    const std::string text = err;
    mj_deleteModel(m);
    throw ModelError(mjcf.string() + ": MuJoCo compiler warning: " + text);
  }
  return ModelPtr(m, MjModelDeleter{});
}

ModelPtr loadModelFromString(const std::string& xml, const std::filesystem::path& dir) {
  // MuJoCo 2.2.2 loads XML only from files (mj_loadXML); the virtual file
  // system is for assets.  Write a private temporary file next to the assets.
  static std::atomic<int> counter{0};
  const auto base = dir.empty() ? std::filesystem::temp_directory_path() : dir;
  const auto path = base / (".reemvs_inline_" + std::to_string(::getpid()) + "_" +
                            std::to_string(counter++) + ".xml");
  {
    std::ofstream f(path);
    f << xml;
  }
  try {
    auto m = loadModel(path);
    std::filesystem::remove(path);
    return m;
  } catch (...) {
    std::filesystem::remove(path);
    throw;
  }
}

DataPtr makeData(const mjModel& m) {
  mjData* d = mj_makeData(&m);
  if (!d) throw ModelError("mj_makeData failed");
  return DataPtr(d);
}

void computePositions(const mjModel& m, mjData& d) {
  mj_kinematics(&m, &d);
  mj_comPos(&m, &d);
  mj_camlight(&m, &d);
}

int requireId(const mjModel& m, mjtObj type, const std::string& name) {
  const int id = mj_name2id(&m, type, name.c_str());
  if (id < 0) throw ModelError("model has no " + std::string(mju_type2Str(type)) + " named '" + name + "'");
  return id;
}

int warningCount(const mjData& d) {
  int n = 0;
  for (int i = 0; i < mjNWARNING; ++i) n += d.warning[i].number;
  return n;
}

std::string describeNewWarnings(const mjData& d, const int* counts_before) {
  std::ostringstream s;
  for (int i = 0; i < mjNWARNING; ++i) {
    if (d.warning[i].number > counts_before[i]) {
      if (s.tellp() > 0) s << "; ";
      s << "MuJoCo warning: " << warningName(i) << " (info " << d.warning[i].lastinfo << ")";
    }
  }
  return s.str();
}

}  // namespace reemvs
