#pragma once
// The parameters of the camera's image formation, as plain values: what the
// scenario's camera keys set (image_chain.hpp's ImageEffectsConfig) and the
// kernels take (lens.hpp, sensor.hpp, bayer.hpp, which stay inside reemvs).
#include "reemvs/core/enum_names.hpp"
#include "reemvs/core/pose.hpp"

namespace reemvs {

// (k1, k2, p1, p2, k3), OpenCV's order.
using DistortionCoeffs = Eigen::Matrix<double, 5, 1>;

// The 2 x 2 tile, its top row then its bottom row, from the image's top-left pixel.
enum class BayerPattern { None, RGGB, BGGR, GRBG, GBRG };
inline constexpr EnumName<BayerPattern> kBayerPatternNames[] = {{BayerPattern::None, "none"},
                                                                {BayerPattern::RGGB, "rggb"},
                                                                {BayerPattern::BGGR, "bggr"},
                                                                {BayerPattern::GRBG, "grbg"},
                                                                {BayerPattern::GBRG, "gbrg"}};
constexpr const auto& enumNames(BayerPattern) { return kBayerPatternNames; }

struct SensorNoiseParams {
  double read_std_dn = 0.0;    // DN: read noise (0: none)
  double gain_e_per_dn = 0.0;  // electrons per DN (0: no shot noise)
  int jpeg_quality = 0;        // 1..100: JPEG at this quality; 0: raw
};

}  // namespace reemvs
