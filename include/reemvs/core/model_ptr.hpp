#pragma once
// The compiled MuJoCo model as a shared handle, declared without MuJoCo's
// headers: a controller's interface (control/controller.hpp) names the
// nominal model without pulling them in.  sim/mujoco.hpp loads one;
// sim/kinematic_model.hpp is the robot's belief built on it.
#include <memory>

struct mjModel_;  // MuJoCo's: typedef struct mjModel_ mjModel (mjmodel.h)

namespace reemvs {

// A compiled model never changes after loading; several worlds may share it.
using ModelPtr = std::shared_ptr<const mjModel_>;

}  // namespace reemvs
