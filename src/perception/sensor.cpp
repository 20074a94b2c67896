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
    std::size_t k = static_cast<std::size_t>(rng_.next() % kTableSize);  // this frame's window
    const int row_bytes = in.cols * in.channels();
    for (int r = 0; r < in.rows; ++r) {
      const unsigned char* src = in.ptr<unsigned char>(r);
      unsigned char* dst = out.ptr<unsigned char>(r);
      for (int i = 0; i < row_bytes; ++i) {
        const float v = src[i] + sigma_[src[i]] * table_[k];
        k = k + 1 == kTableSize ? 0 : k + 1;
        const int x = static_cast<int>(v + 0.5f);  // rounds v >= 0; anything below 0.5 becomes 0 after the clamp
        dst[i] = static_cast<unsigned char>(x < 0 ? 0 : x > 255 ? 255 : x);
      }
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
