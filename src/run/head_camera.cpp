#include "head_camera.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "reemvs/perception/marker_layout.hpp"
#include "reemvs/sim/camera.hpp"
#include "stopwatch.hpp"

namespace reemvs {

namespace {
// The intrinsics the detector believes: the true ones with the calibration error.
CameraIntrinsics withCalibrationError(CameraIntrinsics K, const CalibrationError& e) {
  K.fx *= e.focal_scale;
  K.fy *= e.focal_scale;
  K.cx += e.principal_offset_px.x();
  K.cy += e.principal_offset_px.y();
  return K;
}
}  // namespace

HeadCamera::HeadCamera(const mjModel& m, const Scenario& s, bool may_pipeline, bool need_images)
    : m_(m),
      s_(s),
      cam_(requireId(m, mjOBJ_CAMERA, s.camera.name)),
      K_(intrinsicsFromModel(m, cam_, s.camera.width, s.camera.height)),
      K_believed_(withCalibrationError(K_, s.perception.calibration)),
      hand_set_(handMarkers(m, s.perception.hand_markers)),
      object_spec_(objectMarkerSpec(m)),
      hand_site_(requireId(m, mjOBJ_SITE, hand_set_.primary().site)),
      object_site_(requireId(m, mjOBJ_SITE, object_spec_.site)),
      frame_every_(std::max(1L, std::lround(1.0 / s.camera.rate_hz / s.timestep_s))),
      latency_steps_(std::lround(s.camera.latency_s / s.timestep_s)),
      lens_(K_, s.camera.distortion),
      rectification_(K_believed_,
                     s.camera.distortion + s.perception.calibration.distortion_offset),
      lens_then_rectification_(lens_, rectification_),
      aruco_(K_believed_, hand_set_, object_spec_),
      ideal_(K_, hand_set_, object_spec_, s.perception.ideal, s.seed),
      sensor_(s.camera.noise, s.seed),
      object_occlusion_(m, object_spec_) {
  if (s.camera.bayer != BayerPattern::None)
    sampling_ = separateLens() ? lens_.mosaicRemap(s.camera.bayer) : lens_then_rectification_.mosaicRemap(s.camera.bayer);
  for (const HandMarker& hm : hand_set_.members) hand_occlusion_.emplace_back(m, hm.spec);
  const bool aruco = s.perception.mode == PerceptionMode::Aruco;
  if (aruco && s.camera.exposure_s > 0 && s.camera.blur_subframes >= 2) {
    exposure_steps_ = std::max(1L, std::lround(s.camera.exposure_s / s.timestep_s));
    // At most one render per physics step of the exposure (its first and last step included), so that
    // the renders never outlast it into the next frame.
    subframes_ = static_cast<int>(std::min<long>(s.camera.blur_subframes, exposure_steps_ + 1));
  }
  // The image of a frame is due latency_steps after its capture: with one
  // step or more, it can be rendered meanwhile on a thread of its own.
  if (may_pipeline && !need_images && aruco && latency_steps_ >= 1 && exposure_steps_ == 0) {
    const int in_flight = static_cast<int>((latency_steps_ + frame_every_ - 1) / frame_every_) + 1;
    worker_ = std::make_unique<CameraWorker>(m, cam_, cv::Size(s.camera.width, s.camera.height), s.camera.render,
                                             in_flight + 1);
  } else if (aruco || need_images) {
    renderer_ = std::make_unique<OffscreenRenderer>(m);
    render_every_frame_ = true;
  } else if (!s.perception.ideal.aruco_bands.empty()) {
    renderer_ = std::make_unique<OffscreenRenderer>(m);  // for the frames in a band only
  }
  rules_without_bands_ = s.perception.ideal;
  rules_without_bands_.missed_bands.clear();
}

void HeadCamera::maskHidden(Observations& ob, double stamp) const {
  for (const auto& e : s_.events) {
    if (e.type != EventType::HideMarker || stamp < e.start_s || stamp >= e.end_s) continue;
    MarkerObservation& o = e.marker == EventMarker::Hand ? ob.hand : ob.object;
    o.detected = false;
    o.status = MarkerStatus::Lost;
  }
}

const cv::Mat& HeadCamera::renderNow(World& world, StageTimes& st) {
  const cv::Mat& img = renderer_->render(m_, world.data(), cam_, s_.camera.width, s_.camera.height, s_.camera.render);
  st.render += renderer_->lastDrawSeconds();
  st.readback += renderer_->lastReadbackSeconds();
  return img;
}

const HeadCamera::Capture* HeadCamera::capture(long k, double t, World& world, StageTimes& st) {
  if (due(k)) ++frames_;
  if (worker_) {
    worker_->submit(world.data());  // observed when due, in arrived()
    pending_.push_back({k + latency_steps_, t, {}});
    return nullptr;
  }
  if (exposure_steps_ > 0) {
    if (due(k)) {
      exposing_ = true;
      subframe_ = 0;
      exposure_start_ = k;
      exposure_stamp_ = t + 0.5 * static_cast<double>(exposure_steps_) * s_.timestep_s;
    }
    return exposeSubframe(k, world, st);
  }
  last_ = Capture{};
  if (render_every_frame_) {
    last_.image = &renderNow(world, st);
    throughTheLens(last_.image, st);
  }
  return observe(k, t, world, st);
}

const HeadCamera::Capture* HeadCamera::exposeSubframe(long k, World& world, StageTimes& st) {
  const cv::Mat& img = renderNow(world, st);
  const auto t0 = Clock::now();
  if (subframe_ == 0) {
    accumulated_.create(img.size(), CV_32FC3);  // allocated once, for the first frame
    accumulated_.setTo(0);
  }
  cv::accumulate(img, accumulated_);
  ++subframe_;
  if (subframe_ < subframes_) {
    // The next render: evenly from the exposure's start (render 0) to its end (render n - 1), each on a
    // step of its own (subframes_ <= exposure steps + 1).
    next_subframe_ = std::max(k + 1, exposure_start_ + std::lround(static_cast<double>(subframe_) *
                                                                   static_cast<double>(exposure_steps_) /
                                                                   static_cast<double>(subframes_ - 1)));
    st.render += since(t0);
    return nullptr;
  }
  exposing_ = false;
  accumulated_.convertTo(exposed_image_, CV_8UC3, 1.0 / subframes_);
  st.render += since(t0);
  last_ = Capture{};
  last_.image = &exposed_image_;
  throughTheLens(last_.image, st);
  return observe(k, exposure_stamp_, world, st);
}

const HeadCamera::Capture* HeadCamera::observe(long k, double stamp, World& world, StageTimes& st) {
  if (s_.perception.mode == PerceptionMode::Aruco) {
    const auto t1 = Clock::now();
    last_.observations = aruco_.detect(*last_.image, stamp);
    st.detection += since(t1);
  } else {
    const Pose wMc = opticalCameraPose(world.data(), cam_);
    const Pose cMw = wMc.inverse();
    const Pose wMm = world.siteWorldPose(hand_site_), wMo = world.siteWorldPose(object_site_);
    // Ideal perception's cost (the occlusion rays, mostly) counts as detection.
    const auto t1 = Clock::now();
    hidden_.hand.assign(s_.perception.ideal.occlusion ? hand_occlusion_.size() : 0, false);  // no allocation after the first frame
    hidden_.object = false;
    if (s_.perception.ideal.occlusion) {
      for (size_t i = 0; i < hand_occlusion_.size(); ++i)
        hidden_.hand[i] = hand_occlusion_[i].hidden(m_, world.data(), wMc.translation(), wMm * hand_set_.members[i].mMx);
      hidden_.object = object_occlusion_.hidden(m_, world.data(), wMc.translation(), wMo);
    }
    last_.observations = ideal_.observe(cMw * wMm, cMw * wMo, stamp, hidden_);
    st.detection += since(t1);
    if (!s_.perception.ideal.aruco_bands.empty()) arucoInBands(world, cMw * wMm, cMw * wMo, stamp, st);
  }
  maskHidden(last_.observations, stamp);
  pending_.push_back({k + latency_steps_, stamp, last_.observations});
  return &last_;
}

void HeadCamera::arucoInBands(World& world, const Pose& cMm, const Pose& cMo, double stamp, StageTimes& st) {
  // A marker in one of ArUco's bands that the other rules pass and nothing hides.
  const auto arucos = [&](int id, double side, const Pose& cMx, bool hidden) {
    return !hidden && inBand(s_.perception.ideal.aruco_bands, id, cMx) && idealRulesPass(K_, rules_without_bands_, id, side, cMx);
  };
  bool hand = false;
  for (size_t i = 0; i < hand_set_.members.size(); ++i) {
    const HandMarker& hm = hand_set_.members[i];
    hand = hand || arucos(hm.spec.id, hm.spec.side, cMm * hm.mMx, i < hidden_.hand.size() && hidden_.hand[i]);
  }
  const bool object = arucos(object_spec_.id, object_spec_.side, cMo, hidden_.object);
  if (!hand && !object) return;
  const cv::Mat* img = last_.image;
  if (!img) {
    img = &renderNow(world, st);
    throughTheLens(img, st);
  }
  const auto t0 = Clock::now();
  aruco_.reset();  // frames in a band are not consecutive: no search region from an earlier one
  const Observations found = aruco_.detect(*img, stamp);
  st.detection += since(t0);
  if (hand) last_.observations.hand = found.hand;
  if (object) last_.observations.object = found.object;
}

bool HeadCamera::separateLens() const {
  // JPEG, between the lens and the rectification, keeps them apart; else they are one remap, before the rest.
  return s_.camera.noise.jpeg_quality > 0 && !lens_then_rectification_.identity();
}

void HeadCamera::throughTheLens(const cv::Mat*& img, StageTimes& st) {
  const double ae_target = s_.camera.auto_exposure_target_dn;
  const BayerPattern bayer = s_.camera.bayer;
  // A pinhole, believed a pinhole, an ideal 3-chip sensor: the image as rendered.
  if (bayer == BayerPattern::None && lens_then_rectification_.identity() && sensor_.identity() && ae_target <= 0)
    return;
  const auto t0 = Clock::now();
  const bool apart = separateLens();
  // A Bayer sensor through a lens, fixed exposure: the samples and their noise in one pass.
  const bool noise_on_sampling = bayer != BayerPattern::None && !sampling_.empty() && ae_target <= 0 && sensor_.noisy();
  if (noise_on_sampling) {
    const NoiseFrame noise = sensor_.frame(img->rows, img->cols);  // the mosaic: the render's size, one byte a pixel
    sampling_.apply(*img, sensed_, &noise);
    img = &sensed_;
  } else if (bayer != BayerPattern::None) {
    if (sampling_.empty())
      mosaic(*img, raw_, bayer);
    else
      sampling_.apply(*img, raw_);
    img = &raw_;
  } else if (apart) {
    lens_.apply(*img, distorted_);
    img = &distorted_;
  } else if (!lens_then_rectification_.identity()) {
    lens_then_rectification_.apply(*img, rectified_);
    img = &rectified_;
  }
  if (ae_target > 0) {
    autoExpose(*img, exposed_, ae_target);
    img = &exposed_;
  }
  if (sensor_.noisy() && !noise_on_sampling) {
    sensor_.addNoise(*img, sensed_);
    img = &sensed_;
  }
  if (bayer != BayerPattern::None) {
    demosaic(*img, colour_, bayer);
    img = &colour_;
  }
  if (s_.camera.noise.jpeg_quality > 0) {
    sensor_.compress(*img, compressed_);
    img = &compressed_;
  }
  if (apart) {
    rectification_.apply(*img, rectified_);
    img = &rectified_;
  }
  st.image_effects += since(t0);
}

std::optional<Observations> HeadCamera::arrived(long k, StageTimes& st) {
  std::optional<Observations> out;
  while (!pending_.empty() && pending_.front().due <= k) {
    Pending& f = pending_.front();
    if (worker_) {
      const cv::Mat* img = &worker_->oldest();
      throughTheLens(img, st);
      const auto t1 = Clock::now();
      f.ob = aruco_.detect(*img, f.stamp);
      st.detection += since(t1);
      worker_->release();
      maskHidden(f.ob, f.stamp);
    }
    out = f.ob;
    pending_.pop_front();
  }
  return out;
}

void HeadCamera::finish(StageTimes& st) {
  if (!worker_) return;
  worker_->stop();
  st.render = worker_->renderSeconds();
  st.readback = worker_->readbackSeconds();
  st.camera_wait = worker_->waitSeconds();
}

}  // namespace reemvs
