#pragma once
// The recorder: one TraceRow (run/trace.hpp) per control cycle, built from
// the cycle's input and output and from ground truth, which only the
// recorder and the scoring read.
#include <string>
#include <vector>

#include "reemvs/control/controller.hpp"
#include "reemvs/run/trace.hpp"
#include "reemvs/sim/kinematic_model.hpp"
#include "reemvs/sim/world.hpp"

namespace reemvs {

// The longest name of a controller's own trace column.
inline constexpr size_t kMaxColumnNameLength = 64;

class Recorder {
 public:
  // The true hand-marker and object-marker sites of the world's model; the
  // goal oMm* and the image size, to score and describe each cycle; the
  // nominal model, for the calibration error (where the robot believes its
  // hand marker is, whatever the controller).
  Recorder(int hand_site, int object_site, const Pose& oMmstar, int width, int height, ModelPtr nominal);
  // The controller's own columns (Controller::columns()), before the first
  // row.  Throws InputError (key "columns") for a name that is not letters,
  // digits and '_', that is already a column, or a well-known name (controller.hpp).
  void setExtraColumns(std::vector<std::string> names);

  // The row of one cycle: what the controllers had and did, and the truth.
  TraceRow row(const ControlInput& in, const ControlOutput& out, const VecX& q_true, const World& truth);
  const std::vector<std::string>& extraColumns() const { return extra_columns_; }

 private:
  int hand_site_, object_site_;
  Pose oMmstar_;
  int width_, height_;
  KinematicModel belief_;
  std::vector<std::string> jla_columns_;  // kColumnJlaPrefix + each joint's name
  std::vector<std::string> extra_columns_;
};

}  // namespace reemvs
