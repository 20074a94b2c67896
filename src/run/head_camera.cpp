#include "head_camera.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "reemvs/perception/aruco_perception.hpp"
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

HeadCamera::HeadCamera(const mjModel& m, const CameraConfig& camera, const PerceptionConfig& perception,
                       const CameraSchedule& schedule, std::uint64_t seed, const DetectorFactory& detector,
                       bool may_pipeline, bool need_images, bool may_render_regions)
    : m_(m),
      c_(camera),
      p_(perception),
      sch_(schedule),
      cam_(requireId(m, mjOBJ_CAMERA, camera.name)),
      K_(intrinsicsFromModel(m, cam_, camera.width, camera.height)),
      K_believed_(withCalibrationError(K_, perception.calibration)),
      hand_set_(handMarkers(m, perception.hand_markers)),
      object_spec_(objectMarkerSpec(m)),
      hand_site_(requireId(m, mjOBJ_SITE, hand_set_.primary().site)),
      object_site_(requireId(m, mjOBJ_SITE, object_spec_.site)),
      chain_(camera.effects,
             ImageChainSetup{K_, K_believed_, camera.effects.distortion + perception.calibration.distortion_offset, seed}),
      ideal_(K_, hand_set_, object_spec_, perception.ideal, seed, perception.set_plate_gate_deg),
      object_occlusion_(m, object_spec_) {
  const DetectorParams dp{K_believed_, hand_set_, object_spec_, perception.set_plate_gate_deg};
  detector_ = detector ? detector(dp) : std::make_unique<ArucoPerception>(dp.K, dp.hand, dp.object);
  if (!detector_) throw std::invalid_argument("the detector factory made no detector");
  builtin_ = dynamic_cast<ArucoPerception*>(detector_.get());
  if (builtin_) {
    builtin_->setFollowing(perception.follow_markers);
    builtin_->setPlateGateDeg(dp.set_plate_gate_deg);
  }
  for (const HandMarker& hm : hand_set_.members) hand_occlusion_.emplace_back(m, hm.spec);
  const bool aruco = perception.mode == PerceptionMode::Aruco;
  // The image of a frame is due latency_steps after its capture: with one
  // step or more, it can be rendered meanwhile on a thread of its own.
  if (may_pipeline && !need_images && aruco && sch_.latency_steps >= 1 && sch_.exposure_steps == 0) {
    const int in_flight = static_cast<int>((sch_.latency_steps + sch_.frame_every - 1) / sch_.frame_every) + 1;
    worker_ = std::make_unique<CameraWorker>(m, cam_, cv::Size(camera.width, camera.height), camera.render, in_flight + 1);
  } else if (aruco || need_images) {
    renderer_ = leaseRenderer(m);
    render_every_frame_ = true;
    if (may_render_regions && aruco && !need_images && chain_.empty() && sch_.exposure_steps == 0 &&
        renderer_->rendersParts(camera.render))
      region_detector_ = dynamic_cast<ArucoPerception*>(detector_.get());
  } else if (!perception.ideal.aruco_bands.empty()) {
    renderer_ = leaseRenderer(m);  // for the frames in a band only
    band_detector_ = dynamic_cast<ArucoPerception*>(detector_.get());
    band_regions_ = band_detector_ && may_render_regions && chain_.empty() && renderer_->rendersParts(camera.render);
  }
  rules_without_bands_ = perception.ideal;
  rules_without_bands_.missed_bands.clear();
}

HeadCamera::~HeadCamera() = default;

int HeadCamera::followedFrames() const { return builtin_ ? builtin_->followedImages() : 0; }

const cv::Mat& HeadCamera::renderNow(World& world, StageTimes& st) {
  const cv::Mat& img = renderer_->render(m_, world.data(), cam_, c_.width, c_.height, c_.render);
  chargeRender(st);
  return img;
}

void HeadCamera::chargeRender(StageTimes& st) const {
  st.render += renderer_->lastDrawSeconds();
  st.readback += renderer_->lastReadbackSeconds();
}

const HeadCamera::Capture* HeadCamera::capture(long k, double t, World& world, StageTimes& st) {
  if (due(k)) ++frames_;
  if (worker_) {
    worker_->submit(world.data());  // observed when due, in arrived()
    pending_.push_back({k + sch_.latency_steps, t, {}, sightsNow(world, nullptr)});
    return nullptr;
  }
  if (sch_.exposure_steps > 0) {
    if (due(k)) {
      exposing_ = true;
      subframe_ = 0;
      exposure_start_ = k;
      exposure_stamp_ = t + 0.5 * static_cast<double>(sch_.exposure_steps) * sch_.timestep_s;
    }
    return exposeSubframe(k, world, st);
  }
  last_ = Capture{};
  region_.reset();
  if (region_detector_) {
    region_ = region_detector_->searchRegion(cv::Size(c_.width, c_.height));
    if (region_) {
      frame_.create(c_.height, c_.width, CV_8UC3);
      renderer_->renderRegionInto(m_, world.data(), cam_, frame_, *region_, c_.render);
      ++region_frames_;
      chargeRender(st);
      last_.image = &frame_;
    }
  }
  if (render_every_frame_ && !region_) {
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
  if (subframe_ < sch_.subframes) {
    // The next render: evenly from the exposure's start (render 0) to its end (render n - 1), each on a
    // step of its own (subframes_ <= exposure steps + 1).
    next_subframe_ = std::max(k + 1, exposure_start_ + std::lround(static_cast<double>(subframe_) *
                                                                   static_cast<double>(sch_.exposure_steps) /
                                                                   static_cast<double>(sch_.subframes - 1)));
    st.render += since(t0);
    return nullptr;
  }
  exposing_ = false;
  accumulated_.convertTo(exposed_image_, CV_8UC3, 1.0 / sch_.subframes);
  st.render += since(t0);
  last_ = Capture{};
  last_.image = &exposed_image_;
  throughTheLens(last_.image, st);
  return observe(k, exposure_stamp_, world, st);
}

const HeadCamera::Capture* HeadCamera::observe(long k, double stamp, World& world, StageTimes& st) {
  if (p_.mode == PerceptionMode::Aruco && region_) {
    // Only the search region was rendered: detect there, or render the whole
    // frame and search it, as detect() would have.
    auto t1 = Clock::now();
    std::optional<Observations> ob = region_detector_->detectInSearchRegion(*last_.image, stamp);
    st.detection += since(t1);
    if (!ob) {
      ++region_misses_;
      last_.image = &renderNow(world, st);
      t1 = Clock::now();
      ob = region_detector_->detectInWholeImage(*last_.image, stamp);
      st.detection += since(t1);
    }
    last_.observations = *ob;
  } else if (p_.mode == PerceptionMode::Aruco) {
    const auto t1 = Clock::now();
    last_.observations = detector_->detect(*last_.image, stamp);
    st.detection += since(t1);
  } else {
    const Pose wMc = opticalCameraPose(world.data(), cam_);
    const Pose cMw = wMc.inverse();
    const Pose wMm = world.siteWorldPose(hand_site_), wMo = world.siteWorldPose(object_site_);
    // Ideal perception's cost (the occlusion rays, mostly) counts as detection.
    const auto t1 = Clock::now();
    hidden_.hand.assign(p_.ideal.occlusion ? hand_occlusion_.size() : 0, false);  // no allocation after the first frame
    hidden_.object = false;
    if (p_.ideal.occlusion) {
      for (size_t i = 0; i < hand_occlusion_.size(); ++i)
        hidden_.hand[i] = hand_occlusion_[i].hidden(m_, world.data(), wMc.translation(), wMm * hand_set_.members[i].mMx);
      hidden_.object = object_occlusion_.hidden(m_, world.data(), wMc.translation(), wMo);
    }
    // ArUco following (perception.follow_markers) keeps both markers of the
    // previous image through the bands where its search misses them.
    const bool followed = p_.follow_markers && builtin_ && both_seen_before_;
    last_.observations = ideal_.observe(cMw * wMm, cMw * wMo, stamp, hidden_, followed);
    st.detection += since(t1);
    if (!p_.ideal.aruco_bands.empty() && !followed) arucoInBands(world, cMw * wMm, cMw * wMo, stamp, st);
  }
  last_.stamp = stamp;
  both_seen_before_ = last_.observations.hand.detected && last_.observations.object.detected;
  pending_.push_back({k + sch_.latency_steps, stamp, last_.observations, sightsNow(world, &last_.observations)});
  return &last_;
}

HeadCamera::Sights HeadCamera::sightsNow(const World& world, const Observations* ob) const {
  Sights out;
  const mjData& d = world.data();
  const Pose wMc = opticalCameraPose(d, cam_);
  const Pose cMw = wMc.inverse();
  // A rendered image always shows what hides a marker; ideal perception only with its occlusion on.
  const bool occlusion = p_.mode == PerceptionMode::Aruco || p_.ideal.occlusion;
  if (!ob || !ob->hand.detected) {
    // The hand is in view when any member of its set is; else the primary's cause.
    const Pose wMm = world.siteWorldPose(hand_site_);
    for (size_t i = 0; i < hand_set_.members.size(); ++i) {
      const HandMarker& hm = hand_set_.members[i];
      const Pose wMx = wMm * hm.mMx;
      const MarkerSight s = markerSight(K_, hm.spec.side, cMw * wMx, p_.ideal, occlusion ? &hand_occlusion_[i] : nullptr,
                                        m_, d, wMc.translation(), wMx);
      if (i == 0 || s.cause == SightCause::InView) out.hand = s;
      if (s.cause == SightCause::InView) break;
    }
  }
  if (!ob || !ob->object.detected) {
    const Pose wMo = world.siteWorldPose(object_site_);
    out.object = markerSight(K_, object_spec_.side, cMw * wMo, p_.ideal, occlusion ? &object_occlusion_ : nullptr,
                             m_, d, wMc.translation(), wMo);
  }
  return out;
}

void HeadCamera::arucoInBands(World& world, const Pose& cMm, const Pose& cMo, double stamp, StageTimes& st) {
  // A marker in one of ArUco's bands that the other rules pass and nothing hides.
  // (Not called for markers followed from the previous frame: their bands do not apply, see observe.)
  const auto arucos = [&](int id, double side, const Pose& cMx, bool hidden) {
    return !hidden && inBand(p_.ideal.aruco_bands, id, cMx) && idealRulesPass(K_, rules_without_bands_, id, side, cMx);
  };
  bool hand = false;
  for (size_t i = 0; i < hand_set_.members.size(); ++i) {
    const HandMarker& hm = hand_set_.members[i];
    hand = hand || arucos(hm.spec.id, hm.spec.side, cMm * hm.mMx, i < hidden_.hand.size() && hidden_.hand[i]);
  }
  const bool object = arucos(object_spec_.id, object_spec_.side, cMo, hidden_.object);
  if (!hand && !object) return;
  const cv::Mat* img = last_.image;
  const auto renderWhole = [&] {
    img = &renderNow(world, st);
    throughTheLens(img, st);
  };
  if (band_detector_) {
    // Searched first around the markers (where the truth puts them, grown as
    // the detector grows its own search region), and rendered only there
    // when it can be (a pinhole image as rendered); the whole frame, as
    // below, when a marker to decide on is not found there.  Either way the
    // same pixels are searched, so rendering by region changes nothing.
    std::vector<cv::Point2f> corners;
    const float w = static_cast<float>(c_.width), h = static_cast<float>(c_.height);
    const auto add = [&](double side, const Pose& cMx) {
      if (cMx.translation().z() <= 0) return;  // behind the camera: not in the image
      // Clamped a frame's size beyond the image (a corner near the camera's plane projects far out).
      for (const ImagePoint& c : projectMarkerCorners(K_, cMx, side))
        if (std::isfinite(c.x) && std::isfinite(c.y))
          corners.emplace_back(std::clamp(c.x, -w, 2 * w), std::clamp(c.y, -h, 2 * h));
    };
    for (const HandMarker& hm : hand_set_.members) add(hm.spec.side, cMm * hm.mMx);
    add(object_spec_.side, cMo);
    const cv::Rect region =
        corners.empty() ? cv::Rect() : ArucoPerception::grown(cv::boundingRect(corners), cv::Size(c_.width, c_.height));
    if (region.area() > 0) {
      const cv::Mat* searched = img;
      if (!searched && band_regions_) {
        frame_.create(c_.height, c_.width, CV_8UC3);
        renderer_->renderRegionInto(m_, world.data(), cam_, frame_, region, c_.render);
        ++region_frames_;
        chargeRender(st);
        searched = &frame_;
      } else if (!searched) {
        renderWhole();
        searched = img;
      }
      const auto t0 = Clock::now();
      detector_->reset();  // frames in a band are not consecutive
      const Observations found = band_detector_->detectInRegion(*searched, region, stamp);
      st.detection += since(t0);
      if ((!hand || found.hand.detected) && (!object || found.object.detected)) {
        if (hand) last_.observations.hand = found.hand;
        if (object) last_.observations.object = found.object;
        return;
      }
      if (searched == &frame_) ++region_misses_;
    }
  }
  if (!img) renderWhole();
  const auto t0 = Clock::now();
  detector_->reset();  // frames in a band are not consecutive: no search region from an earlier one
  const Observations found = detector_->detect(*img, stamp);
  st.detection += since(t0);
  if (hand) last_.observations.hand = found.hand;
  if (object) last_.observations.object = found.object;
}

void HeadCamera::throughTheLens(const cv::Mat*& img, StageTimes& st) {
  if (chain_.empty()) return;  // a pinhole, believed a pinhole, an ideal three-chip sensor: the image as rendered
  const auto t0 = Clock::now();
  img = &chain_.apply(*img);
  st.image_effects += since(t0);
}

std::optional<HeadCamera::Arrival> HeadCamera::arrived(long k, StageTimes& st) {
  std::optional<Arrival> out;
  while (!pending_.empty() && pending_.front().due <= k) {
    Pending& f = pending_.front();
    if (worker_) {
      const cv::Mat* img = &worker_->oldest();
      throughTheLens(img, st);
      const auto t1 = Clock::now();
      f.ob = detector_->detect(*img, f.stamp);
      st.detection += since(t1);
      worker_->release();
    }
    out = Arrival{f.stamp, f.ob, f.sights};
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
