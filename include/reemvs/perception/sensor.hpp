#pragma once
// The head camera's sensor and transport: per pixel and channel,
// Gaussian read noise and signal-dependent shot noise on the image the lens
// formed, then, optionally, JPEG compression at a quality (as a ROS
// compressed image transport would), before the robot rectifies and detects.
// Without JPEG the head camera rectifies first (the lens and the
// rectification as one remap, lens.hpp) and the noise falls on the image
// the detector reads.
//
//   v' = v + sigma(v) g,   sigma(v)^2 = read_std^2 + v / gain,   g ~ N(0, 1)
//
// v in DN (0-255); gain in electrons per DN, so that a pixel of v DN collected
// v gain electrons, whose Poisson noise sqrt(v gain) e- is sqrt(v / gain) DN
// (gain 0: no shot noise).  Seeded: g comes from a table of 2^21 standard
// normals drawn once from the scenario's seed (stream kStreamImageNoise), read
// from a seeded offset each frame, so that a frame costs one multiply-add per
// byte (a Gaussian per byte would cost ~20 times that), in 16-bit fixed point
// (g to 1/4096, sigma to 1/1024 DN or coarser as it grows: beside the 1 DN
// of the result's rounding, nothing) over the rows in parallel.  Consecutive frames
// therefore share the table's values at other offsets: each frame's noise is
// Gaussian and independent of the image, and frames are as independent as
// shifted windows of one white-noise table are.
#include <algorithm>
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "reemvs/core/rng.hpp"
#include "reemvs/perception/image_params.hpp"

namespace reemvs {

// One frame's noise as SensorNoise::addNoise draws it, for a pass that makes
// the frame's samples itself (MosaicRemap, bayer.hpp): the noise of sample
// (row, byte b of the row) is add(v, row(r)[b]).
struct NoiseFrame {
  const std::int16_t* table;  // the standard normals
  std::size_t start, row_bytes, wrap;
  const std::int16_t* sigma;  // sigma(v), fixed point
  int shift;                  // fraction bits of sigma g
  const std::int16_t* row(int r) const { return table + (start + static_cast<std::size_t>(r) * row_bytes) % wrap; }
  // v + sigma g, rounded and clipped, in integers: the one rule of the noise.
  static std::uint8_t noisy(int v, std::int32_t sigma_v, std::int16_t g, int shift) {
    const std::int32_t n = v + ((sigma_v * g + (std::int32_t{1} << (shift - 1))) >> shift);
    return static_cast<std::uint8_t>(std::min(std::max(n, std::int32_t{0}), std::int32_t{255}));
  }
  std::uint8_t add(int v, std::int16_t g) const { return noisy(v, sigma[v], g, shift); }
  // add() over the first n bytes of row r (in may be out), vectorised.
  void addToRow(const std::uint8_t* in, std::uint8_t* out, int n, int r) const;
};

class SensorNoise {
 public:
  static constexpr std::size_t kTableSize = std::size_t{1} << 21;
  SensorNoise(const SensorNoiseParams& p, std::uint64_t seed);
  // No noise and no JPEG: the image passes untouched.
  bool identity() const { return !noisy_ && p_.jpeg_quality <= 0; }
  bool noisy() const { return noisy_; }
  // in: 8-bit image (any channels, continuous or not, a Bayer mosaic
  // included: bayer.hpp); out: same size and type.  The noise, then JPEG.
  void apply(const cv::Mat& in, cv::Mat& out);
  // The two apart (a Bayer camera demosaics between them): read and shot noise only; JPEG only.
  void addNoise(const cv::Mat& in, cv::Mat& out);
  void compress(const cv::Mat& in, cv::Mat& out);
  // The next frame's noise for an image of rows x row_bytes (what addNoise
  // would draw for it: the same values, the same seeded stream); noisy() only.
  NoiseFrame frame(int rows, int row_bytes);

 private:
  SensorNoiseParams p_;
  bool noisy_;  // read or shot noise
  static constexpr int kNormalFractionBits = 12;
  std::array<std::int16_t, 256> sigma_q_{};  // sigma(v), DN, fixed point
  int shift_ = 0;                            // fraction bits of sigma_q g
  std::vector<std::int16_t> table_;          // standard normals, kNormalFractionBits fixed point
  Rng rng_;
  std::vector<unsigned char> jpeg_;
};

// Auto-exposure: `in` scaled by one gain so that its mean (over all channels)
// becomes target_dn, the gain limited to [kMinAutoExposureGain,
// kMaxAutoExposureGain] (a camera's exposure and gain range), saturating at
// 255.  Returns the gain applied.  Applied before the sensor's noise, which
// therefore follows the exposed signal.
inline constexpr double kMinAutoExposureGain = 0.25, kMaxAutoExposureGain = 4.0;
double autoExpose(const cv::Mat& in, cv::Mat& out, double target_dn);

}  // namespace reemvs
