#include "video_out.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "reemvs/core/errors.hpp"
#include "reemvs/run/outputs.hpp"
#include "reemvs/sim/camera.hpp"
#include "reemvs/sim/mujoco.hpp"
#include "reemvs/sim/renderer.hpp"
#include "stopwatch.hpp"

namespace reemvs {

namespace {
constexpr int kTrailWidthPx = 3;
const cv::Scalar kTrailColor(0, 200, 0), kTrailJlaColor(0, 0, 255);  // BGR: green; red while JLA acts

// A PNG written as every other output is (atomically, every byte checked):
// throws when the image cannot be encoded or the file written.
void writePngAtomic(const std::filesystem::path& path, const cv::Mat& image) {
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", image, png)) throw OutputError("cannot encode " + path.string());
  writeFileAtomic(path, std::string(png.begin(), png.end()));
}
}  // namespace

VideoOut::VideoOut(const std::filesystem::path& path, double fps, const mjModel& m, int ext_cam, cv::Size head,
                   cv::Size ext)
    : path_(path), m_(m), ext_cam_(ext_cam), head_(head), ext_(ext) {
  if (ext_cam < 0 || ext_cam >= m.ncam) throw std::invalid_argument("video: bad external camera id");
  ext_K_ = intrinsicsFromModel(m, ext_cam, ext.width, ext.height);
  ext_fixed_ = m.cam_bodyid[ext_cam] == 0;
  const auto even = [](int v) { return v + (v & 1); };
  const cv::Size size(even(head.width + ext.width), even(std::max(head.height, ext.height)));
  writer_ = std::make_unique<H264Writer>(path, size, fps);
  slots_.reserve(kBuffers);
  for (int i = 0; i < kBuffers; ++i) {
    slots_.emplace_back(m);
    slots_.back().frame = cv::Mat::zeros(size, CV_8UC3);
  }
  trail_color_ = cv::Mat::zeros(ext, CV_8UC3);
  trail_alpha_ = cv::Mat::zeros(ext, CV_8UC1);
  worker_ = std::make_unique<RenderWorker>(m, kBuffers, RenderWorker::Results::Consumed,
                                           [this](OffscreenRenderer& r, mjData& d, int i) { job(r, d, i); });
}

VideoOut::~VideoOut() {
  try {
    finish();
  } catch (...) {
    // A destructor must not throw; finish() reports the failure to callers that ask.
  }
}

cv::Mat VideoOut::headPane() {
  return slots_[static_cast<size_t>(worker_->acquire())].frame(cv::Rect(0, 0, head_.width, head_.height));
}

void VideoOut::commit(const mjData& d, const Vec3& hand_world, bool jla_active) {
  Slot& s = slots_[static_cast<size_t>(worker_->acquire())];  // the slot headPane() gave
  s.state.capture(d);
  s.hand = hand_world;
  s.jla = jla_active;
  worker_->submit();
}

namespace {
void drawAxes(cv::Mat& img, const CameraIntrinsics& K, const Pose& cMx, double len) {
  const Vec3 o = cMx.translation();
  if (o.z() <= 0.01) return;
  const Vec2 po = K.project(o);
  const cv::Scalar colors[3] = {{0, 0, 255}, {0, 255, 0}, {255, 0, 0}};
  for (int a = 0; a < 3; ++a) {
    const Vec3 p = o + len * cMx.linear().col(a);
    if (p.z() <= 0.01) continue;
    const Vec2 pp = K.project(p);
    cv::line(img, {int(po.x()), int(po.y())}, {int(pp.x()), int(pp.y())}, colors[a], 2, cv::LINE_AA);
  }
}
}  // namespace

namespace {
// White text on a dark band, legible on any image.
void label(cv::Mat& img, const std::string& text, cv::Point at) {
  int base = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &base);
  const cv::Rect band(at.x - 3, at.y - size.height - 3, size.width + 6, size.height + base + 5);
  cv::Mat roi = img(band & cv::Rect(0, 0, img.cols, img.rows));
  roi *= 0.4;
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, {255, 255, 255}, 1, cv::LINE_AA);
}
}  // namespace

std::string videoCaption(double t, const std::vector<TraceRow>& trace) {
  char buf[320];
  if (trace.empty()) {
    std::snprintf(buf, sizeof buf, "t %.2f s", t);
    return buf;
  }
  const TraceRow& r = trace.back();
  char vision[96] = "vision: not measured";
  if (r.hand_active)
    std::snprintf(vision, sizeof vision, "vision |e_t| %.1f mm |e_r| %.2f deg", 1000 * r.e.head<3>().norm(),
                  r.e.tail<3>().norm() * 180 / M_PI);
  std::snprintf(buf, sizeof buf, "t %.2f s  %s  gaze %s\ntruth |e_t| %.1f mm |e_r| %.2f deg\nhand marker %s, object marker %s",
                t, vision, r.gaze_active ? (std::to_string(static_cast<int>(std::lround(r.gaze_e_px.norm()))) + " px").c_str() : "-",
                1000 * r.true_err_t, r.true_err_r * 180 / M_PI, toString(r.hand_status), toString(r.object_status));
  return buf;
}

void VideoOut::addFrame(const cv::Mat& image, const Observations& ob, const CameraIntrinsics& K,
                        const std::string& caption, const mjData& d, const Vec3& hand_world, bool jla_active) {
  cv::Mat head = headPane();
  image.copyTo(head);
  for (const auto* o : {&ob.hand, &ob.object})
    if (o->detected) drawAxes(head, K, o->cMx.cMx(), 0.05);
  cv::drawMarker(head, {int(K.cx), int(K.cy)}, {255, 255, 255}, cv::MARKER_CROSS, 20, 1);
  if (ob.hand.detected && ob.object.detected) {
    const Vec2 p = K.project(0.5 * (ob.hand.cMx.translation() + ob.object.cMx.translation()));
    cv::circle(head, {int(p.x()), int(p.y())}, 6, {0, 255, 255}, 2);
  }
  int y = 18;
  for (size_t a = 0, b; a <= caption.size(); a = b + 1, y += 18) {
    b = caption.find('\n', a);
    if (b == std::string::npos) b = caption.size();
    label(head, caption.substr(a, b - a), {8, y});
  }
  label(head, "head camera: the image the detector saw; axes: detections", {8, head.rows - 10});
  commit(d, hand_world, jla_active);
}

void VideoOut::finish() {
  if (finished_) return;
  finished_ = true;
  worker_->finish();  // rethrows a failure of the worker
  writer_->close();
  if (last_ >= 0) writePngAtomic(path_.parent_path() / "video_last_frame.png", slots_[static_cast<size_t>(last_)].frame);
}

void VideoOut::job(OffscreenRenderer& r, mjData& d, int idx) {
  Slot& s = slots_[static_cast<size_t>(idx)];
  const auto t0 = Clock::now();
  composeExternal(r, d, s);
  external_s_ += since(t0);
  if (last_ < 0) writePngAtomic(path_.parent_path() / "video_first_frame.png", s.frame);
  const auto t1 = Clock::now();
  writer_->write(s.frame);
  encode_s_ += since(t1);
  last_ = idx;
}

void VideoOut::composeExternal(OffscreenRenderer& r, mjData& d, Slot& s) {
  // The external view at the state the loop handed over: positions only.
  s.state.applyTo(m_, d);
  cv::Mat ext = s.frame(cv::Rect(head_.width, 0, ext_.width, ext_.height));
  r.renderInto(m_, d, ext_cam_, ext);

  // The trail: each segment drawn once into a colour layer and an
  // anti-aliased coverage mask, then blended over the bounding box of what is
  // drawn.  A camera on a moving body needs every point re-projected: redraw.
  const Pose eMw = opticalCameraPose(d, ext_cam_).inverse();
  trail_.push_back({s.hand, s.jla});
  if (!ext_fixed_) {
    trail_color_.setTo(cv::Scalar::all(0));
    trail_alpha_.setTo(cv::Scalar::all(0));
    trail_box_ = cv::Rect();
  }
  const auto pixel = [&](const Vec3& w, cv::Point& px) {
    const Vec3 c = eMw * w;
    if (c.z() <= 0) return false;
    const Vec2 p = ext_K_.project(c);
    px = cv::Point(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())));
    return true;
  };
  // Segment i joins points i-1 and i: only the newest for a fixed camera, all otherwise.
  for (size_t i = ext_fixed_ ? trail_.size() - 1 : 1; i >= 1 && i < trail_.size(); ++i) {
    cv::Point a, b;
    if (!pixel(trail_[i - 1].world, a) || !pixel(trail_[i].world, b)) continue;
    // The colour layer is drawn wider than the mask so that the mask's
    // anti-aliased edge blends with the colour, not with black.
    cv::line(trail_color_, a, b, trail_[i].jla ? kTrailJlaColor : kTrailColor, kTrailWidthPx + 2, cv::LINE_8);
    cv::line(trail_alpha_, a, b, cv::Scalar(255), kTrailWidthPx, cv::LINE_AA);
    const cv::Rect seg = cv::Rect(a, b) + cv::Size(1, 1);
    const cv::Rect grown(seg.x - kTrailWidthPx, seg.y - kTrailWidthPx, seg.width + 2 * kTrailWidthPx,
                         seg.height + 2 * kTrailWidthPx);
    trail_box_ = trail_box_.area() ? (trail_box_ | grown) : grown;
  }
  const cv::Rect box = trail_box_ & cv::Rect(0, 0, ext_.width, ext_.height);
  if (box.area() > 0) blendTrail(ext, box);
  label(ext, "external view: the hand's trail (red: joint-limit avoidance acting)", {8, ext.rows - 10});
}

void VideoOut::blendTrail(cv::Mat& ext, const cv::Rect& box) {
  cv::Mat dst = ext(box);
  const cv::Mat col = trail_color_(box), alpha = trail_alpha_(box);
  for (int y = 0; y < box.height; ++y) {
    auto* o = dst.ptr<cv::Vec3b>(y);
    const auto* c = col.ptr<cv::Vec3b>(y);
    const auto* a = alpha.ptr<unsigned char>(y);
    for (int x = 0; x < box.width; ++x) {
      if (!a[x]) continue;
      const int w = a[x];
      for (int ch = 0; ch < 3; ++ch) o[x][ch] = static_cast<unsigned char>((o[x][ch] * (255 - w) + c[x][ch] * w + 127) / 255);
    }
  }
}

}  // namespace reemvs
