#pragma once
// Image formation as data: the camera's effects between the render and the
// detector, an ordered list of ImageEffect objects composed once per run from
// the camera's config.  In order: the lens (its distortion), the exposure
// (auto-exposure), the sensor (read and shot noise, on the Bayer mosaic or on
// three samples per pixel), the demosaicing, the transport's JPEG, and the
// robot's rectification with its calibration.  The image a detector gets is
// therefore a pinhole image of the believed intrinsics (detector.hpp).
//
// Fusions are compositions the chain makes, not branches in the camera:
//   - the lens and the rectification are one remap (LensThenRectification)
//     unless JPEG lies between them;
//   - with a Bayer sensor, the samples are taken straight through that remap
//     onto the mosaic (MosaicRemap), and, with fixed exposure, the noise is
//     added to each sample as it is made.
// Each gives the same image as its parts in sequence (tests/perception:
// CameraEffects, Bayer), in one pass fewer.
//
// To add an effect: its kernel (a file of its own), its config field and
// schema line in ImageEffectsConfig below, and its place in the list that
// the ImageChain constructor (image_chain.cpp) builds.
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "reemvs/core/camera_intrinsics.hpp"
#include "reemvs/core/rng.hpp"
#include "reemvs/core/schema.hpp"
#include "reemvs/perception/image_params.hpp"

namespace reemvs {

// The keys of the scenario's camera section that shape the image (README,
// scenarios/reference.yaml).  Zero everywhere: an ideal pinhole camera, the
// image as rendered.
struct ImageEffectsConfig {
  DistortionCoeffs distortion = DistortionCoeffs::Zero();  // the lens (k1, k2, p1, p2, k3); zero: a pinhole
  SensorNoiseParams noise{};  // read and shot noise, JPEG transport; zero: an ideal sensor
  // The sensor's colour filter: one sample per pixel through this Bayer tile,
  // the noise on the samples, then demosaiced; none: three samples per pixel.
  BayerPattern bayer = BayerPattern::None;
  // Auto-exposure: each image scaled so that its mean is this (DN) before the
  // sensor's noise, the gain limited to [1/4, 4]; 0: fixed exposure.
  double auto_exposure_target_dn = 0.0;
};

template <class A>
void visitSchema(A& c, ImageEffectsConfig& e) {
  c.vector("distortion", e.distortion, between(-2, 2, "|k_i| <= 2"));
  c.section("noise", [&](auto& n) {
    n.number("read_std_dn", e.noise.read_std_dn, between(0, 100, "0..100 DN"));
    n.number("gain_e_per_dn", e.noise.gain_e_per_dn, between(0, 1e6, "0 (no shot noise) or up to 1e6 e-/DN"));
    n.integer("jpeg_quality", e.noise.jpeg_quality, between(0, 100, "0 (raw) or 1..100"));
  });
  c.choice("bayer", e.bayer);
  c.number("auto_exposure_target_dn", e.auto_exposure_target_dn, between(0, 255, "0 (off) or up to 255 DN"));
}

// What the chain is made for besides its config: the true intrinsics (the
// render's, the lens's), the robot's calibration (its rectification), and
// the seed of the sensor's noise.
struct ImageChainSetup {
  CameraIntrinsics K{};                 // true
  CameraIntrinsics K_believed{};        // calibrated
  DistortionCoeffs believed_distortion = DistortionCoeffs::Zero();
  std::uint64_t seed = 1;
};

// One step of image formation.
class ImageEffect {
 public:
  virtual ~ImageEffect() = default;
  virtual const char* name() const = 0;
  // The image after this effect; the result stays valid until the next call.
  virtual const cv::Mat& apply(const cv::Mat& in) = 0;
};

class ImageChain {
 public:
  ImageChain(const ImageEffectsConfig& config, const ImageChainSetup& setup);
  ~ImageChain();
  // No effect: the image as rendered reaches the detector.
  bool empty() const { return effects_.empty(); }
  // The image through every effect, in order (`in` itself when empty).
  const cv::Mat& apply(const cv::Mat& in);
  // The effects' names, in order (e.g. "bayer_sampling_with_noise", "demosaic").
  std::vector<std::string> names() const;

 private:
  struct Parts;                  // the lens models and the sensor the effects refer to
  std::unique_ptr<Parts> parts_;  // declared first: outlives effects_
  std::vector<std::unique_ptr<ImageEffect>> effects_;
};

}  // namespace reemvs
