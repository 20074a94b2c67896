#include "reemvs/sim/encoder.hpp"

#include <cmath>
#include <stdexcept>

namespace reemvs {

Encoders::Encoders(int n, EncoderParams params, Rng rng) : params_(std::move(params)), rng_(rng), buf_(n) {
  if (params_.bias.size() == 0) params_.bias = VecX::Zero(n);
  if (params_.bias.size() != n)
    throw std::invalid_argument("encoder bias: expected " + std::to_string(n) + " joints, got " +
                                std::to_string(params_.bias.size()));
  if (params_.noise_std < 0.0 || params_.resolution < 0.0)
    throw std::invalid_argument("encoder noise and resolution must be >= 0");
}

MeasuredJoints Encoders::read(const VecX& q_true, double stamp) {
  MeasuredJoints out(VecX::Zero(buf_.size()), stamp);
  read(q_true, stamp, out);
  return out;
}

void Encoders::read(const VecX& q_true, double stamp, MeasuredJoints& out) {
  if (q_true.size() != buf_.size()) throw std::invalid_argument("Encoders::read: wrong joint count");
  out.q_.resize(buf_.size());
  for (int i = 0; i < buf_.size(); ++i) {
    double q = q_true[i] + params_.bias[i];
    if (params_.noise_std > 0.0) q += params_.noise_std * rng_.normal();
    if (params_.resolution > 0.0) q = std::round(q / params_.resolution) * params_.resolution;
    out.q_[i] = q;
  }
  out.stamp_ = stamp;
}

}  // namespace reemvs
