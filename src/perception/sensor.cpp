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

void SensorNoise::addNoise(const cv::Mat& in, cv::Mat& out) {
  if (in.depth() != CV_8U) throw std::invalid_argument("SensorNoise: 8-bit images only");
  if (!noisy_) {
    in.copyTo(out);
  } else {
    out.create(in.size(), in.type());
    const int row_bytes = in.cols * in.channels();
    const std::size_t rb = static_cast<std::size_t>(row_bytes);
    const std::size_t bytes = rb * static_cast<std::size_t>(in.rows);
    // This frame's window of the table: one contiguous run when it fits; row
    // r starts r rows into it (wrapping only for an image larger than the table).
    const std::size_t start = bytes < kTableSize ? static_cast<std::size_t>(rng_.next() % (kTableSize - bytes)) : 0;
    const std::size_t wrap = kTableSize - rb + 1;
    const int shift = shift_;
    const std::int32_t half = std::int32_t{1} << (shift - 1);
    cv::parallel_for_(cv::Range(0, in.rows), [&](const cv::Range& rows) {
      constexpr int kBlock = 1024;
      std::int16_t sig[kBlock];
      for (int r = rows.start; r < rows.end; ++r) {
        const unsigned char* src = in.ptr<unsigned char>(r);
        unsigned char* dst = out.ptr<unsigned char>(r);
        const std::int16_t* g = table_.data() + (start + static_cast<std::size_t>(r) * rb) % wrap;
        // In blocks, two passes each, so that the second vectorises: sigma(v)
        // looked up, then v + sigma g rounded and clipped, in integers.
        for (int b = 0; b < row_bytes; b += kBlock) {
          const int n = std::min(kBlock, row_bytes - b);
          for (int i = 0; i < n; ++i) sig[i] = sigma_q_[src[b + i]];
          for (int i = 0; i < n; ++i) {
            const std::int32_t noisy = src[b + i] + ((std::int32_t{sig[i]} * g[b + i] + half) >> shift);
            dst[b + i] = static_cast<unsigned char>(std::min(std::max(noisy, 0), 255));
          }
        }
      }
    });
  }
}

double autoExpose(const cv::Mat& in, cv::Mat& out, double target_dn) {
  const cv::Scalar mu = cv::mean(in.reshape(1));
  const double gain = std::clamp(mu[0] > 0 ? target_dn / mu[0] : kMaxAutoExposureGain, kMinAutoExposureGain,
                                 kMaxAutoExposureGain);
  in.convertTo(out, in.type(), gain);
  return gain;
}

}  // namespace reemvs
