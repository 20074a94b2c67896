#pragma once
// The true world: the compiled model and its mjData, stepped at the physics
// rate.  Ground truth read from here is for recording, scoring and the ideal
// perception only; controllers never receive a World (see KinematicModel).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "reemvs/core/pose.hpp"
#include "reemvs/sim/mujoco.hpp"
#include "reemvs/sim/robot.hpp"

namespace reemvs {

// A mocap body placed at `pose` over [from_s, until_s) of the simulated time
// and parked at kParkedPosition otherwise (a distractor that comes and goes).
struct MocapPresence {
  int mocap = -1;  // index into mjData::mocap_pos
  Pose pose = Pose::Identity();
  double from_s = 0.0, until_s = 0.0;
  bool presentAt(double t) const { return t >= from_s && t < until_s; }
};
// m, in the world: far below the floor and beyond any camera's far plane, so
// neither drawn nor in the way of a ray.
inline const Vec3 kParkedPosition(0.0, 0.0, -1000.0);

class World {
 public:
  explicit World(ModelPtr model);

  const mjModel& model() const { return *model_; }
  const Robot& robot() const { return robot_; }
  const mjData& data() const { return *data_; }
  // Mutable access for the motor loops (ctrl) and the renderer (mjv_updateScene).
  mjData& data() { return *data_; }

  double time() const { return data_->time; }
  double timestep() const { return model_->opt.timestep; }

  // Place the robot at rest at q (velocities zero) and recompute positions.
  void reset(const VecX& q);
  // Place the object (the mocap body "object") at wMo and recompute positions.
  void setObjectPose(const Pose& wMo);

  // Mocap bodies that come and go with the time (applied now, on reset and
  // after every step).
  void setMocapSchedule(std::vector<MocapPresence> schedule);
  // Place the scheduled bodies as they are at time t without stepping (the
  // feasibility oracle's look at the end of a run).
  void showMocapScheduleAt(double t);

  // One physics step.  Returns a fault description if MuJoCo warned (instability,
  // full buffers) or raised an error during the step; the state is then not to be trusted.
  std::optional<std::string> step();

  // mj_step computes positions (body, site, camera frames) before it
  // integrates, so after a step they are those of the step's start, one step
  // behind qpos.  This recomputes them for the current qpos (once per step; a
  // no-op until the next step).  The pose accessors below call it; call it
  // before rendering data().  The physics does not depend on it: the next
  // step recomputes everything from qpos.
  void syncPositions() { refreshPositions(); }

  // Ground truth.
  VecX trueJointPositions() const { return robot_.jointPositions(*data_); }
  VecX trueJointVelocities() const { return robot_.jointVelocities(*data_); }
  Pose siteWorldPose(int site_id) const;
  Pose bodyWorldPose(int body_id) const;

 private:
  // The const accessors read positions through this cache: it recomputes
  // mjData's derived positions (never the state: qpos, qvel, time) once per
  // step, so a const World answers for the current qpos.
  void refreshPositions() const;
  void applySchedule(double t);
  ModelPtr model_;
  Robot robot_;
  DataPtr data_;
  int object_mocap_ = -1;
  std::vector<MocapPresence> schedule_;
  mutable bool positions_stale_ = false;  // a step has run since positions were computed
  std::array<int, mjNWARNING> warnings_before_{};
};

}  // namespace reemvs
