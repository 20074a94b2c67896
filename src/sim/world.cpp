#include "reemvs/sim/world.hpp"

#include "reemvs/core/errors.hpp"

namespace reemvs {

World::World(ModelPtr model) : model_(std::move(model)), robot_(*model_), data_(makeData(*model_)) {
  const int body = mj_name2id(model_.get(), mjOBJ_BODY, "object");
  if (body >= 0) object_mocap_ = model_->body_mocapid[body];
  mj_forward(model_.get(), data_.get());
}

void World::reset(const VecX& q) {
  mj_resetData(model_.get(), data_.get());
  robot_.setJointPositions(*data_, q);
  applySchedule(data_->time);
  mj_forward(model_.get(), data_.get());
  positions_stale_ = false;
  warnings_before_.fill(0);
}

void World::setObjectPose(const Pose& wMo) {
  if (object_mocap_ < 0) throw ModelError("model has no mocap body named 'object'");
  const Vec3 t = wMo.translation();
  const Eigen::Quaterniond q(wMo.linear());
  double* pos = data_->mocap_pos + 3 * object_mocap_;
  double* quat = data_->mocap_quat + 4 * object_mocap_;
  pos[0] = t.x(), pos[1] = t.y(), pos[2] = t.z();
  quat[0] = q.w(), quat[1] = q.x(), quat[2] = q.y(), quat[3] = q.z();
  mj_forward(model_.get(), data_.get());
  positions_stale_ = false;
}

void World::setMocapSchedule(std::vector<MocapPresence> schedule) {
  for (const MocapPresence& p : schedule)
    if (p.mocap < 0 || p.mocap >= model_->nmocap) throw ModelError("mocap schedule: no mocap body " + std::to_string(p.mocap));
  schedule_ = std::move(schedule);
  showMocapScheduleAt(data_->time);
}

void World::showMocapScheduleAt(double t) {
  applySchedule(t);
  mj_forward(model_.get(), data_.get());
  positions_stale_ = false;
}

void World::applySchedule(double t) {
  for (const MocapPresence& p : schedule_) {
    const bool here = p.presentAt(t);
    const Vec3 x = here ? Vec3(p.pose.translation()) : kParkedPosition;
    const Eigen::Quaterniond q(here ? Mat3(p.pose.linear()) : Mat3::Identity());
    double* pos = data_->mocap_pos + 3 * p.mocap;
    double* quat = data_->mocap_quat + 4 * p.mocap;
    pos[0] = x.x(), pos[1] = x.y(), pos[2] = x.z();
    quat[0] = q.w(), quat[1] = q.x(), quat[2] = q.y(), quat[3] = q.z();
  }
}

void World::refreshPositions() const {
  if (!positions_stale_) return;
  computePositions(*model_, *data_);
  positions_stale_ = false;
}

std::optional<std::string> World::step() {
  for (int i = 0; i < mjNWARNING; ++i) warnings_before_[static_cast<size_t>(i)] = data_->warning[i].number;
  try {
    mj_step(model_.get(), data_.get());
    positions_stale_ = true;
    if (!schedule_.empty()) applySchedule(data_->time);
  } catch (const MujocoError& e) {
    return std::string(e.what());
  }
  const std::string w = describeNewWarnings(*data_, warnings_before_.data());
  takeMujocoWarning();
  if (!w.empty()) return w;
  return std::nullopt;
}

Pose World::siteWorldPose(int site_id) const {
  refreshPositions();
  return poseFromMujoco(data_->site_xpos + 3 * site_id, data_->site_xmat + 9 * site_id);
}
Pose World::bodyWorldPose(int body_id) const {
  refreshPositions();
  return poseFromMujoco(data_->xpos + 3 * body_id, data_->xmat + 9 * body_id);
}

}  // namespace reemvs
