#include "reemvs/perception/sensor.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

namespace reemvs {

SensorNoise::SensorNoise(const SensorNoiseParams& p, std::uint64_t seed)
    : p_(p),
      noisy_(p.read_std_dn > 0 || p.gain_e_per_dn > 0),
      rng_(seed, kStreamImageNoise) {
  if (p.read_std_dn < 0 || p.gain_e_per_dn < 0 || p.jpeg_quality < 0 || p.jpeg_quality > 100)
    throw std::invalid_argument("SensorNoise: read_std >= 0, gain >= 0, 0 <= jpeg_quality <= 100");
  if (!noisy_) return;
  std::array<double, 256> sigma{};
  for (int v = 0; v < 256; ++v)
    sigma[static_cast<size_t>(v)] = std::sqrt(p.read_std_dn * p.read_std_dn + (p.gain_e_per_dn > 0 ? v / p.gain_e_per_dn : 0.0));
  // sigma in fixed point with as many fraction bits as the largest allows (up to 10: 1/1024 DN).
  const double largest = *std::max_element(sigma.begin(), sigma.end());
  int bits = 10;
  while (bits > 0 && largest * std::ldexp(1.0, bits) > 32767.0) --bits;
  shift_ = kNormalFractionBits + bits;
  for (int v = 0; v < 256; ++v)
    sigma_q_[static_cast<size_t>(v)] =
        static_cast<std::int16_t>(std::lround(std::min(sigma[static_cast<size_t>(v)] * std::ldexp(1.0, bits), 32767.0)));
  table_.resize(kTableSize);
  const double limit = 32767.0 / std::ldexp(1.0, kNormalFractionBits);  // |g| < 8: all but 1e-15 of normals
  for (std::int16_t& g : table_)
    g = static_cast<std::int16_t>(std::lround(std::clamp(rng_.normal(), -limit, limit) * std::ldexp(1.0, kNormalFractionBits)));
}

void SensorNoise::apply(const cv::Mat& in, cv::Mat& out) {
  addNoise(in, out);
  if (p_.jpeg_quality > 0) compress(out, out);
}

void SensorNoise::compress(const cv::Mat& in, cv::Mat& out) {
  if (p_.jpeg_quality <= 0) {
    in.copyTo(out);
    return;
  }
  cv::imencode(".jpg", in, jpeg_, {cv::IMWRITE_JPEG_QUALITY, p_.jpeg_quality});
  cv::imdecode(jpeg_, cv::IMREAD_UNCHANGED, &out);
}

NoiseFrame SensorNoise::frame(int rows, int row_bytes) {
  if (!noisy_) throw std::logic_error("SensorNoise::frame: no noise to draw");
  const std::size_t rb = static_cast<std::size_t>(row_bytes);
  const std::size_t bytes = rb * static_cast<std::size_t>(rows);
  // This frame's window of the table: one contiguous run when it fits; row
  // r starts r rows into it (wrapping only for an image larger than the table).
  const std::size_t start = bytes < kTableSize ? static_cast<std::size_t>(rng_.next() % (kTableSize - bytes)) : 0;
  return {table_.data(), start, rb, kTableSize - rb + 1, sigma_q_.data(), shift_};
}

void NoiseFrame::addToRow(const std::uint8_t* in, std::uint8_t* out, int n, int r) const {
  const std::int16_t* g = row(r);
  const int sh = shift;  // a local: the byte stores below may alias any member, this one included
  // In blocks, two passes each, so that the second vectorises: sigma(v)
  // looked up, then noisy().
  constexpr int kBlock = 1024;
  std::int16_t sig[kBlock];
  for (int b = 0; b < n; b += kBlock) {
    const int m = std::min(kBlock, n - b);
    for (int i = 0; i < m; ++i) sig[i] = sigma[in[b + i]];
    for (int i = 0; i < m; ++i) out[b + i] = noisy(in[b + i], sig[i], g[b + i], sh);
  }
}

void SensorNoise::addNoise(const cv::Mat& in, cv::Mat& out) {
  if (in.depth() != CV_8U) throw std::invalid_argument("SensorNoise: 8-bit images only");
  if (!noisy_) {
    in.copyTo(out);
    return;
  }
  out.create(in.size(), in.type());
  const int row_bytes = in.cols * in.channels();
  const NoiseFrame f = frame(in.rows, row_bytes);
  cv::parallel_for_(cv::Range(0, in.rows), [&](const cv::Range& rows) {
    for (int r = rows.start; r < rows.end; ++r) f.addToRow(in.ptr<std::uint8_t>(r), out.ptr<std::uint8_t>(r), row_bytes, r);
  });
}

double autoExpose(const cv::Mat& in, cv::Mat& out, double target_dn) {
  const cv::Scalar mu = cv::mean(in.reshape(1));
  const double gain = std::clamp(mu[0] > 0 ? target_dn / mu[0] : kMaxAutoExposureGain, kMinAutoExposureGain,
                                 kMaxAutoExposureGain);
  in.convertTo(out, in.type(), gain);
  return gain;
}

}  // namespace reemvs
