#pragma once
// Why a marker was not detected (SightCause, run/trace.hpp), as the simulator
// tells it from the true world at the image's capture.  A record for the
// run's diagnostics, made beside perception, never handed to a controller.
// The limits are ideal perception's (ideal_perception.hpp: ArUco's as measured
// on the rig unless the scenario says otherwise), the occlusion test too
// (occlusion.hpp), tested in this order.
#include <mujoco/mujoco.h>

#include "reemvs/core/camera_intrinsics.hpp"
#include "reemvs/core/pose.hpp"
#include "reemvs/perception/ideal_perception.hpp"
#include "reemvs/perception/occlusion.hpp"
#include "reemvs/run/trace.hpp"

namespace reemvs {

// The sight of the marker of `side` at cMx (the true optical frame) and wMx
// (the world), the camera centre at wPc; positions in d current.  The
// incidence and size limits are the scenario's (perception.ideal: ArUco's as
// measured by default); occlusion is tested only when `occlusion` is given.
MarkerSight markerSight(const CameraIntrinsics& K, double side, const Pose& cMx, const IdealPerceptionParams& rules,
                        const OcclusionTest* occlusion, const mjModel& m, const mjData& d, const Vec3& wPc,
                        const Pose& wMx);


}  // namespace reemvs
