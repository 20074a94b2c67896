#pragma once
// The positions of a simulation state (joint positions and mocap poses), to
// hand to a thread that renders from its own mjData: the render threads
// (camera, video) take one at capture and rebuild the frames from it.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <vector>

#include "reemvs/sim/mujoco.hpp"

namespace reemvs {

struct PositionSnapshot {
  std::vector<mjtNum> qpos, mocap_pos, mocap_quat;

  explicit PositionSnapshot(const mjModel& m)
      : qpos(static_cast<size_t>(m.nq)), mocap_pos(static_cast<size_t>(3 * m.nmocap)),
        mocap_quat(static_cast<size_t>(4 * m.nmocap)) {}

  // Copies d's positions; d must belong to the model this was made for.
  void capture(const mjData& d) {
    std::copy(d.qpos, d.qpos + qpos.size(), qpos.begin());
    std::copy(d.mocap_pos, d.mocap_pos + mocap_pos.size(), mocap_pos.begin());
    std::copy(d.mocap_quat, d.mocap_quat + mocap_quat.size(), mocap_quat.begin());
  }

  // Writes them into d and computes what rendering reads, as the World does
  // (computePositions).
  void applyTo(const mjModel& m, mjData& d) const {
    std::copy(qpos.begin(), qpos.end(), d.qpos);
    std::copy(mocap_pos.begin(), mocap_pos.end(), d.mocap_pos);
    std::copy(mocap_quat.begin(), mocap_quat.end(), d.mocap_quat);
    computePositions(m, d);
  }
};

}  // namespace reemvs
