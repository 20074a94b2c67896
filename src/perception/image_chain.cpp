#include "reemvs/perception/image_chain.hpp"

#include "reemvs/perception/bayer.hpp"
#include "reemvs/perception/lens.hpp"
#include "reemvs/perception/sensor.hpp"

namespace reemvs {

namespace {

// The lens alone (JPEG follows, before the rectification).
class LensEffect : public ImageEffect {
 public:
  explicit LensEffect(const LensDistortion& lens) : lens_(lens) {}
  const char* name() const override { return "lens"; }
  const cv::Mat& apply(const cv::Mat& in) override {
    lens_.apply(in, out_);
    return out_;
  }

 private:
  const LensDistortion& lens_;
  cv::Mat out_;
};

// The lens and the rectification as one remap.
class LensThenRectificationEffect : public ImageEffect {
 public:
  explicit LensThenRectificationEffect(const LensThenRectification& remap) : remap_(remap) {}
  const char* name() const override { return "lens_and_rectification"; }
  const cv::Mat& apply(const cv::Mat& in) override {
    remap_.apply(in, out_);
    return out_;
  }

 private:
  const LensThenRectification& remap_;
  cv::Mat out_;
};

// The Bayer mosaic of a pinhole camera: one sample per pixel of the render.
class MosaicEffect : public ImageEffect {
 public:
  explicit MosaicEffect(BayerPattern p) : p_(p) {}
  const char* name() const override { return "bayer_mosaic"; }
  const cv::Mat& apply(const cv::Mat& in) override {
    mosaic(in, out_, p_);
    return out_;
  }

 private:
  BayerPattern p_;
  cv::Mat out_;
};

// The Bayer samples taken through the lens (and the rectification, when the
// chain fuses them), with the sensor's noise on each as it is made when
// `noise` is given.
class MosaicSamplingEffect : public ImageEffect {
 public:
  MosaicSamplingEffect(MosaicRemap sampling, SensorNoise* noise) : sampling_(std::move(sampling)), noise_(noise) {}
  const char* name() const override { return noise_ ? "bayer_sampling_with_noise" : "bayer_sampling"; }
  const cv::Mat& apply(const cv::Mat& in) override {
    if (noise_) {
      const NoiseFrame frame = noise_->frame(in.rows, in.cols);  // the mosaic: the render's size, one byte a pixel
      sampling_.apply(in, out_, &frame);
    } else {
      sampling_.apply(in, out_);
    }
    return out_;
  }

 private:
  MosaicRemap sampling_;
  SensorNoise* noise_;
  cv::Mat out_;
};

class AutoExposureEffect : public ImageEffect {
 public:
  explicit AutoExposureEffect(double target_dn) : target_(target_dn) {}
  const char* name() const override { return "auto_exposure"; }
  const cv::Mat& apply(const cv::Mat& in) override {
    autoExpose(in, out_, target_);
    return out_;
  }

 private:
  double target_;
  cv::Mat out_;
};

class SensorNoiseEffect : public ImageEffect {
 public:
  explicit SensorNoiseEffect(SensorNoise& sensor) : sensor_(sensor) {}
  const char* name() const override { return "sensor_noise"; }
  const cv::Mat& apply(const cv::Mat& in) override {
    sensor_.addNoise(in, out_);
    return out_;
  }

 private:
  SensorNoise& sensor_;
  cv::Mat out_;
};

class DemosaicEffect : public ImageEffect {
 public:
  explicit DemosaicEffect(BayerPattern p) : p_(p) {}
  const char* name() const override { return "demosaic"; }
  const cv::Mat& apply(const cv::Mat& in) override {
    demosaic(in, out_, p_);
    return out_;
  }

 private:
  BayerPattern p_;
  cv::Mat out_;
};

class JpegEffect : public ImageEffect {
 public:
  explicit JpegEffect(SensorNoise& sensor) : sensor_(sensor) {}
  const char* name() const override { return "jpeg"; }
  const cv::Mat& apply(const cv::Mat& in) override {
    sensor_.compress(in, out_);
    return out_;
  }

 private:
  SensorNoise& sensor_;
  cv::Mat out_;
};

class RectificationEffect : public ImageEffect {
 public:
  explicit RectificationEffect(const Rectification& r) : r_(r) {}
  const char* name() const override { return "rectification"; }
  const cv::Mat& apply(const cv::Mat& in) override {
    r_.apply(in, out_);
    return out_;
  }

 private:
  const Rectification& r_;
  cv::Mat out_;
};

}  // namespace

// What the effects refer to, owned by the chain for its life: the lens
// models and one sensor (its noise stream and its JPEG coder).
struct ImageChain::Parts {
  Parts(const ImageEffectsConfig& c, const ImageChainSetup& s)
      : lens(s.K, c.distortion),
        rectification(s.K_believed, s.believed_distortion),
        lens_then_rectification(lens, rectification),
        sensor(c.noise, s.seed) {}
  LensDistortion lens;
  Rectification rectification;
  LensThenRectification lens_then_rectification;
  SensorNoise sensor;
};

ImageChain::ImageChain(const ImageEffectsConfig& c, const ImageChainSetup& setup)
    : parts_(std::make_unique<Parts>(c, setup)) {
  Parts& p = *parts_;
  const bool bayer = c.bayer != BayerPattern::None;
  const bool remaps = !p.lens_then_rectification.identity();
  const bool jpeg = c.noise.jpeg_quality > 0;
  const bool exposure = c.auto_exposure_target_dn > 0;
  // A pinhole, believed a pinhole, an ideal three-chip sensor: nothing to do.
  if (!bayer && !remaps && p.sensor.identity() && !exposure) return;
  // JPEG, between the lens and the rectification, keeps them apart; else they are one remap, first.
  const bool apart = jpeg && remaps;
  std::vector<std::unique_ptr<ImageEffect>>& list = effects_;
  // The lens: onto the mosaic with a Bayer sensor (the noise on the samples
  // as they are made, with fixed exposure), else onto three samples per pixel.
  bool noise_done = false;
  if (bayer) {
    MosaicRemap sampling = apart ? p.lens.mosaicRemap(c.bayer) : p.lens_then_rectification.mosaicRemap(c.bayer);
    if (sampling.empty()) {
      list.push_back(std::make_unique<MosaicEffect>(c.bayer));
    } else {
      noise_done = !exposure && p.sensor.noisy();
      list.push_back(std::make_unique<MosaicSamplingEffect>(std::move(sampling), noise_done ? &p.sensor : nullptr));
    }
  } else if (apart) {
    list.push_back(std::make_unique<LensEffect>(p.lens));
  } else if (remaps) {
    list.push_back(std::make_unique<LensThenRectificationEffect>(p.lens_then_rectification));
  }
  if (exposure) list.push_back(std::make_unique<AutoExposureEffect>(c.auto_exposure_target_dn));
  if (p.sensor.noisy() && !noise_done) list.push_back(std::make_unique<SensorNoiseEffect>(p.sensor));
  if (bayer) list.push_back(std::make_unique<DemosaicEffect>(c.bayer));
  if (jpeg) list.push_back(std::make_unique<JpegEffect>(p.sensor));
  if (apart) list.push_back(std::make_unique<RectificationEffect>(p.rectification));
}

ImageChain::~ImageChain() = default;

const cv::Mat& ImageChain::apply(const cv::Mat& in) {
  const cv::Mat* img = &in;
  for (const auto& e : effects_) img = &e->apply(*img);
  return *img;
}

std::vector<std::string> ImageChain::names() const {
  std::vector<std::string> out;
  for (const auto& e : effects_) out.emplace_back(e->name());
  return out;
}

}  // namespace reemvs
