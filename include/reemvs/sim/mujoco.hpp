#pragma once
// RAII for MuJoCo's model and data, model loading with MuJoCo's error text,
// and the routing of MuJoCo's error and warning callbacks.
#include <mujoco/mujoco.h>

#include <filesystem>
#include <memory>
#include <string>

#include "reemvs/core/model_ptr.hpp"

namespace reemvs {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using DataPtr = std::unique_ptr<mjData, MjDataDeleter>;

// Thrown from MuJoCo's error callback (mju_error) with MuJoCo's text.
class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Route mju_user_error to a MujocoError and mju_user_warning to a per-thread
// record (read by takeMujocoWarning) instead of stderr and MUJOCO_LOG.TXT.
// Idempotent; called by loadModel.
void installMujocoHandlers();

// The text of the last MuJoCo warning on this thread since the last call, or "".
std::string takeMujocoWarning();

// The most MJCF text a model may have, its included files counted (bytes).
// The shipped scene is 24 kB.  MuJoCo 2.2.2's compile time grows about as
// the square of the bodies (measured on these machines: 2,000 bodies 0.09 s,
// 10,000 1.0 s, 30,000 8.8 s; 84,000 bodies in 4 MiB crashed the compiler),
// so at this cap a model compiles (or is refused) in about 4 s and 90 MB
// (21,000 one-geom bodies in 1 MiB: 4.1 s, 85 MB).
inline constexpr std::uintmax_t kMaxModelTextBytes = 1 << 20;

// Compile an MJCF file.  The file and those it includes must be regular files
// within kMaxModelTextBytes, and any mesh or texture file it names that exists
// a regular file (a FIFO would block the compiler forever).  Throws ModelError
// with the path and MuJoCo's message.
ModelPtr loadModel(const std::filesystem::path& mjcf);

// Compile an MJCF document held in memory (unit tests' small inline models).
// `dir` is where relative asset paths are resolved.
ModelPtr loadModelFromString(const std::string& xml, const std::filesystem::path& dir = {});

DataPtr makeData(const mjModel& m);

// The frames that rendering and ground truth read (body, geom, site, camera,
// light) for d's joint positions and mocap poses, without the dynamics:
// mj_kinematics, mj_comPos, mj_camlight.  The one place both the World and
// the render threads bring positions up to date.
void computePositions(const mjModel& m, mjData& d);

// Id of a named object or throws ModelError naming it.
int requireId(const mjModel& m, mjtObj type, const std::string& name);

// Total count of MuJoCo warnings recorded in d (all kinds).
int warningCount(const mjData& d);

// Describe the warnings in d that are newer than `counts_before` (size mjNWARNING).
std::string describeNewWarnings(const mjData& d, const int* counts_before);

}  // namespace reemvs
