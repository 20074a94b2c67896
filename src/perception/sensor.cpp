#include "reemvs/perception/sensor.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

namespace reemvs {

SensorNoise::SensorNoise(const SensorNoiseParams& p, std::uint64_t seed)
    : p_(p),
      identity_(p.read_std_dn <= 0 && p.gain_e_per_dn <= 0 && p.jpeg_quality <= 0),
      noisy_(p.read_std_dn > 0 || p.gain_e_per_dn > 0),
      rng_(seed, kStreamImageNoise) {
  if (p.read_std_dn < 0 || p.gain_e_per_dn < 0 || p.jpeg_quality < 0 || p.jpeg_quality > 100)
    throw std::invalid_argument("SensorNoise: read_std >= 0, gain >= 0, 0 <= jpeg_quality <= 100");
  for (int v = 0; v < 256; ++v)
    sigma_[static_cast<size_t>(v)] =
        static_cast<float>(std::sqrt(p.read_std_dn * p.read_std_dn + (p.gain_e_per_dn > 0 ? v / p.gain_e_per_dn : 0.0)));
  if (noisy_) {
    table_.resize(kTableSize);
    for (float& g : table_) g = static_cast<float>(rng_.normal());
  }
}

void SensorNoise::apply(const cv::Mat& in, cv::Mat& out) {
  if (in.depth() != CV_8U) throw std::invalid_argument("SensorNoise: 8-bit images only");
  if (!noisy_) {
    in.copyTo(out);
  } else {
    out.create(in.size(), in.type());
    const int row_bytes = in.cols * in.channels();
    row_sigma_.resize(static_cast<size_t>(row_bytes));
    const std::size_t bytes = static_cast<std::size_t>(row_bytes) * static_cast<std::size_t>(in.rows);
    // This frame's window of the table: one contiguous run when it fits, else from the start again.
    std::size_t k = bytes < kTableSize ? static_cast<std::size_t>(rng_.next() % (kTableSize - bytes)) : 0;
    for (int r = 0; r < in.rows; ++r) {
      const unsigned char* src = in.ptr<unsigned char>(r);
      unsigned char* dst = out.ptr<unsigned char>(r);
      if (k + static_cast<std::size_t>(row_bytes) > kTableSize) k = 0;
      const float* g = table_.data() + k;
      // Two passes, so that the second vectorises: sigma(v) looked up, then v + sigma g rounded and clipped.
      float* sig = row_sigma_.data();
      for (int i = 0; i < row_bytes; ++i) sig[i] = sigma_[src[i]];
      for (int i = 0; i < row_bytes; ++i) {
        const float noisy = static_cast<float>(src[i]) + sig[i] * g[i] + 0.5f;  // + 0.5: rounds v >= 0
        dst[i] = static_cast<unsigned char>(std::min(std::max(noisy, 0.0f), 255.0f));
      }
      k += static_cast<std::size_t>(row_bytes);
    }
  }
  if (p_.jpeg_quality > 0) {
    cv::imencode(".jpg", out, jpeg_, {cv::IMWRITE_JPEG_QUALITY, p_.jpeg_quality});
    cv::imdecode(jpeg_, cv::IMREAD_UNCHANGED, &out);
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
