#include "reemvs/perception/aruco_perception.hpp"

#include "reemvs/perception/edge_refine.hpp"
#include "reemvs/perception/marker_follow.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

namespace reemvs {

ArucoPerception::ArucoPerception(const CameraIntrinsics& K, const HandMarkerSet& hand, const MarkerSpec& object)
    : K_(K), hand_(hand), object_(object), dictionary_(markerDictionary()),
      params_(cv::aruco::DetectorParameters::create()) {
  params_->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  params_->cornerRefinementWinSize = 2;
  min_perimeter_rate_ = params_->minMarkerPerimeterRate;
  max_perimeter_rate_ = params_->maxMarkerPerimeterRate;
  // The codes to read back when following (an id outside the dictionary is never followed).
  const auto code = [&](int id) {
    if (id >= 0 && id < dictionary_->bytesList.rows) bits_[id] = markerBits(id);
  };
  code(object_.id);
  for (const HandMarker& m : hand_.members) code(m.spec.id);
}

void ArucoPerception::reset() {
  previous_.clear();
  pending_stamp_.reset();
  pending_corners_.clear();
  pending_ids_.clear();
  last_box_ = cv::Rect();
  followed_.clear();
  frames_followed_ = 0;
}

void ArucoPerception::toGrey(const cv::Mat& bgr, const cv::Rect& roi) { cv::cvtColor(bgr(roi), gray_, cv::COLOR_BGR2GRAY); }

bool ArucoPerception::findBoth(const cv::Mat& bgr, const cv::Rect& roi) {
  toGrey(bgr, roi);
  return searchGrey(bgr.size(), roi);
}

bool ArucoPerception::searchGrey(cv::Size image, const cv::Rect& roi) {
  corners_.clear();
  ids_.clear();
  frames_followed_ = 0;
  // ArUco's perimeter limits are shares of the searched image's larger side:
  // scaled so that a part of the frame accepts the sizes the whole frame would.
  const double part = static_cast<double>(std::max(image.width, image.height)) / std::max(1, std::max(roi.width, roi.height));
  params_->minMarkerPerimeterRate = min_perimeter_rate_ * part;
  params_->maxMarkerPerimeterRate = max_perimeter_rate_ * part;
  cv::aruco::detectMarkers(gray_, dictionary_, corners_, ids_, params_, rejected_);
  if (edge_refine_)
    for (size_t k = 0; k < ids_.size(); ++k) {
      if (!wanted(ids_[k]) || corners_[k].size() != 4) continue;
      std::array<cv::Point2f, 4> q;
      std::copy(corners_[k].begin(), corners_[k].end(), q.begin());
      if (refineQuadByEdges(gray_, q)) std::copy(q.begin(), q.end(), corners_[k].begin());
    }
  if (roi.x != 0 || roi.y != 0)
    for (auto& c : corners_)
      for (auto& p : c) p += cv::Point2f(static_cast<float>(roi.x), static_cast<float>(roi.y));
  return foundBoth();
}

bool ArucoPerception::followEach(const cv::Rect& roi, std::vector<std::vector<cv::Point2f>>& corners,
                                 std::vector<int>& ids) {
  corners.clear();
  ids.clear();
  if (!follow_ || !edge_refine_ || followed_.empty()) return false;
  const cv::Point2f origin(static_cast<float>(roi.x), static_cast<float>(roi.y));
  bool all = true;
  for (const auto& [id, f] : followed_) {
    std::array<cv::Point2f, 4> predicted;
    for (size_t i = 0; i < 4; ++i) predicted[i] = f.corners[i] + f.motion[i] - origin;
    const auto bits = bits_.find(id);
    const std::optional<std::array<cv::Point2f, 4>> q =
        bits == bits_.end() ? std::nullopt : followMarker(gray_, predicted, bits->second);
    if (!q) {
      all = false;
      continue;
    }
    corners.emplace_back();
    for (const cv::Point2f& c : *q) corners.back().push_back(c + origin);
    ids.push_back(id);
  }
  return all;
}

void ArucoPerception::keepFollowed(const std::vector<std::vector<cv::Point2f>>& corners, const std::vector<int>& ids) {
  for (size_t k = 0; k < ids.size(); ++k) {
    for (size_t j = ids_.size(); j-- > 0;)
      if (ids_[j] == ids[k]) {
        ids_.erase(ids_.begin() + static_cast<std::ptrdiff_t>(j));
        corners_.erase(corners_.begin() + static_cast<std::ptrdiff_t>(j));
      }
    ids_.insert(ids_.begin() + static_cast<std::ptrdiff_t>(k), ids[k]);
    corners_.insert(corners_.begin() + static_cast<std::ptrdiff_t>(k), corners[k]);
  }
}

bool ArucoPerception::foundBoth() const {
  const bool hand = std::any_of(ids_.begin(), ids_.end(), [&](int id) { return hand_.find(id) >= 0; });
  const bool object = std::find(ids_.begin(), ids_.end(), object_.id) != ids_.end();
  return hand && object;
}

cv::Rect ArucoPerception::grown(const cv::Rect& box, cv::Size image) {
  const cv::Rect full(0, 0, image.width, image.height);
  const int grow_x = static_cast<int>(kRoiGrowth * box.width) + kRoiMarginPx;
  const int grow_y = static_cast<int>(kRoiGrowth * box.height) + kRoiMarginPx;
  return cv::Rect(box.x - grow_x, box.y - grow_y, box.width + 2 * grow_x, box.height + 2 * grow_y) & full;
}

std::optional<cv::Rect> ArucoPerception::searchRegion(cv::Size image) const {
  // Region of interest: both markers' last corners, grown by kRoiGrowth of
  // their extent and kRoiMarginPx.
  if (!roi_enabled_ || last_box_.area() <= 0) return std::nullopt;
  const cv::Rect roi = grown(last_box_, image);
  if (roi.area() <= 0 || roi == cv::Rect(0, 0, image.width, image.height)) return std::nullopt;
  return roi;
}

Observations ArucoPerception::detect(const cv::Mat& bgr, double stamp) {
  // The search region first; if either marker is not found there, the whole image.
  if (std::optional<Observations> ob = detectInSearchRegion(bgr, stamp)) return *ob;
  return detectInWholeImage(bgr, stamp);
}

std::optional<Observations> ArucoPerception::detectInSearchRegion(const cv::Mat& bgr, double stamp) {
  pending_stamp_.reset();
  const std::optional<cv::Rect> roi = searchRegion(bgr.size());
  if (!roi) return std::nullopt;
  toGrey(bgr, *roi);  // once, for following and, if need be, the search
  std::vector<std::vector<cv::Point2f>> followed_corners;
  std::vector<int> followed_ids;
  const bool all = followEach(*roi, followed_corners, followed_ids);
  // A hand set may show a face it did not show before: searched every kSearchEveryFrames.
  const bool search_due = hand_.members.size() > 1 && frames_followed_ + 1 >= kSearchEveryFrames;
  if (all && !search_due) {
    // The memories observationsFound updates, kept in case a set's gate
    // refuses a followed face (turned beyond its memberGateDeg): then the
    // region is searched for another.
    const auto previous = previous_;
    const auto followed = followed_;
    const cv::Rect box = last_box_;
    corners_ = followed_corners;
    ids_ = followed_ids;
    Observations ob = observationsFound(stamp);
    if (ob.hand.detected && ob.object.detected) {
      ++frames_followed_;
      ++follow_hits_;
      ++roi_hits_;
      return ob;
    }
    previous_ = previous;
    followed_ = followed;
    last_box_ = box;
    // What the gates refused is not kept over what the search finds.
    for (size_t k = followed_ids.size(); k-- > 0;) {
      const bool hand_member = hand_.find(followed_ids[k]) >= 0;
      if ((hand_member && !ob.hand.detected) || (followed_ids[k] == object_.id && !ob.object.detected)) {
        followed_ids.erase(followed_ids.begin() + static_cast<std::ptrdiff_t>(k));
        followed_corners.erase(followed_corners.begin() + static_cast<std::ptrdiff_t>(k));
      }
    }
  }
  searchGrey(bgr.size(), *roi);
  keepFollowed(followed_corners, followed_ids);
  if (!foundBoth()) {
    // The whole image is searched next (detectInWholeImage): the markers
    // followed here are kept there too (the region's pixels are the whole
    // image's, and the follower read no other).
    pending_corners_ = std::move(followed_corners);
    pending_ids_ = std::move(followed_ids);
    pending_stamp_ = stamp;
    return std::nullopt;
  }
  ++roi_hits_;
  return observationsFound(stamp);
}

Observations ArucoPerception::detectInRegion(const cv::Mat& bgr, const cv::Rect& roi, double stamp) {
  findBoth(bgr, roi & cv::Rect(0, 0, bgr.cols, bgr.rows));
  return observationsFound(stamp);
}

Observations ArucoPerception::detectInWholeImage(const cv::Mat& bgr, double stamp) {
  findBoth(bgr, cv::Rect(0, 0, bgr.cols, bgr.rows));
  if (pending_stamp_ && *pending_stamp_ == stamp) keepFollowed(pending_corners_, pending_ids_);
  pending_stamp_.reset();
  pending_corners_.clear();
  pending_ids_.clear();
  return observationsFound(stamp);
}

Observations ArucoPerception::observationsFound(double stamp) {
  Observations out;
  out.object.id = object_.id;
  out.object.stamp = stamp;
  std::vector<std::pair<int, MarkerObservation>> hand_seen;
  for (size_t k = 0; k < ids_.size(); ++k) {
    const int member = hand_.find(ids_[k]);
    if (member >= 0) {
      if (std::any_of(hand_seen.begin(), hand_seen.end(), [&](const auto& h) { return h.first == member; })) continue;
      const MarkerSpec& spec = hand_.members[static_cast<size_t>(member)].spec;
      MarkerObservation ob = estimate(spec.id, spec.side, corners_[k], stamp, previous_[spec.id]);
      if (ob.detected && hand_.members.size() > 1) {
        const double gate_deg = memberGateDeg(hand_, static_cast<size_t>(member), plate_gate_deg_);
        if (incidenceDeg(ob.cMx.cMx()) > gate_deg || ob.reprojection_error > kMaxSetReprojectionPx) continue;
      }
      if (ob.detected) hand_seen.emplace_back(member, ob);
    } else if (ids_[k] == object_.id && !out.object.detected) {
      out.object = estimate(object_.id, object_.side, corners_[k], stamp, previous_[object_.id]);
      // With the set (the harder world's perception) the lid is held to the
      // set's corner fit too: partly hidden, it is found with displaced
      // corners (kMaxSetReprojectionPx).
      if (out.object.detected && hand_.members.size() > 1 && out.object.reprojection_error > kMaxSetReprojectionPx) {
        out.object.detected = false;
        out.object.status = MarkerStatus::Lost;
        out.object.markers_used = 0;
      }
    }
  }
  out.hand = fuseHand(hand_seen, stamp);
  last_box_ = cv::Rect();
  std::map<int, Followed> followed;
  if (out.hand.detected && out.object.detected) {
    std::vector<cv::Point2f> pts;
    const auto remember = [&](int id, const std::array<ImagePoint, 4>& c) {
      Followed& f = followed[id];
      const auto before = followed_.find(id);
      for (size_t i = 0; i < 4; ++i) {
        f.corners[i] = toCv(c[i]);
        f.motion[i] = before == followed_.end() ? cv::Point2f(0, 0) : f.corners[i] - before->second.corners[i];
        pts.push_back(f.corners[i]);
      }
    };
    remember(out.object.id, out.object.corners);
    for (const auto& h : hand_seen) remember(h.second.id, h.second.corners);
    last_box_ = cv::boundingRect(pts);
  }
  followed_ = std::move(followed);
  return out;
}

MarkerObservation ArucoPerception::fuseHand(const std::vector<std::pair<int, MarkerObservation>>& seen,
                                            double stamp) const {
  MarkerObservation out;
  out.id = hand_.primary().id;
  out.stamp = stamp;
  if (seen.empty()) return out;
  // The member that explains its corners best: the start (and, alone, the answer).
  const auto best = std::min_element(seen.begin(), seen.end(), [](const auto& a, const auto& b) {
    return a.second.reprojection_error < b.second.reprojection_error;
  });
  out = best->second;
  out.id = hand_.primary().id;
  out.markers_used = static_cast<int>(seen.size());
  const Pose cMm0 = best->second.cMx.cMx() * hand_.members[static_cast<size_t>(best->first)].mMx.inverse();
  out.cMx = ObservedPose::fromImage(cMm0);
  if (seen.size() == 1) return out;
  // Several: one pose of {m} over every corner seen.
  std::vector<cv::Point3f> obj;
  std::vector<cv::Point2f> img;
  for (const auto& [member, ob] : seen) {
    const HandMarker& hm = hand_.members[static_cast<size_t>(member)];
    const double h = hm.spec.side / 2.0;
    const Vec3 local[4] = {{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
    for (int i = 0; i < 4; ++i) {
      const Vec3 p = hm.mMx * local[i];
      obj.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
      img.push_back(toCv(ob.corners[static_cast<size_t>(i)]));
    }
  }
  cv::Mat R, rvec, tvec;
  cv::eigen2cv(Mat3(cMm0.linear()), R);
  cv::Rodrigues(R, rvec);
  const Vec3 t0 = cMm0.translation();
  tvec = (cv::Mat_<double>(3, 1) << t0.x(), t0.y(), t0.z());
  if (!cv::solvePnP(obj, img, cameraMatrix(K_), cv::noArray(), rvec, tvec, true, cv::SOLVEPNP_ITERATIVE) ||
      !cv::checkRange(rvec) || !cv::checkRange(tvec))
    return out;  // the best member's alone
  cv::Rodrigues(rvec, R);
  Mat3 Re;
  cv::cv2eigen(R, Re);
  const Pose fused = makePose(Re, Vec3(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)));
  std::vector<cv::Point2f> back;
  cv::projectPoints(obj, rvec, tvec, cameraMatrix(K_), cv::noArray(), back);
  double sq = 0;
  for (size_t i = 0; i < img.size(); ++i) sq += std::pow(cv::norm(back[i] - img[i]), 2);
  out.cMx = ObservedPose::fromImage(fused);
  out.reprojection_error = std::sqrt(sq / static_cast<double>(img.size()));
  return out;
}

MarkerObservation ArucoPerception::estimate(int id, double side, const std::vector<cv::Point2f>& corners,
                                            double stamp, std::optional<Pose>& previous) {
  MarkerObservation ob;
  ob.id = id;
  ob.stamp = stamp;
  ob.source = PerceptionMode::Aruco;
  for (int i = 0; i < 4; ++i) ob.corners[static_cast<size_t>(i)] = fromCv(corners[static_cast<size_t>(i)]);
  // Object points in the ArUco marker frame, in the order IPPE_SQUARE requires.
  const float h = static_cast<float>(side / 2.0);
  const std::vector<cv::Point3f> obj = {{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
  std::vector<cv::Mat> rvecs, tvecs;
  cv::Mat errs;
  int n = cv::solvePnPGeneric(obj, corners, cameraMatrix(K_), cv::noArray(), rvecs, tvecs, false, cv::SOLVEPNP_IPPE_SQUARE,
                              cv::noArray(), cv::noArray(), errs);
  // OpenCV 4.6's IPPE (square and general) returns NaN for some quads that
  // are exactly symmetric about the principal point (seen: a plate centred on
  // the optical axis, tilted about x; errors [nan, nan]).  SQPnP solves the
  // same four points to the global minimum, one solution, no ambiguity pair.
  const auto finite = [&] {
    for (int i = 0; i < n; ++i)
      if (!cv::checkRange(rvecs[static_cast<size_t>(i)]) || !cv::checkRange(tvecs[static_cast<size_t>(i)])) return false;
    return n > 0 && cv::checkRange(errs);
  };
  if (!finite())
    n = cv::solvePnPGeneric(obj, corners, cameraMatrix(K_), cv::noArray(), rvecs, tvecs, false, cv::SOLVEPNP_SQPNP, cv::noArray(),
                            cv::noArray(), errs);
  if (n <= 0 || !finite()) return ob;  // not detected
  errs.convertTo(errs, CV_64F);  // solvePnPGeneric returns CV_32F reprojection errors
  auto toPose = [](const cv::Mat& r, const cv::Mat& t) {
    cv::Mat R;
    cv::Rodrigues(r, R);
    Mat3 Re;
    cv::cv2eigen(R, Re);
    return makePose(Re, Vec3(t.at<double>(0), t.at<double>(1), t.at<double>(2)));
  };
  int best = 0;
  if (n >= 2) {
    const double e0 = errs.at<double>(0), e1 = errs.at<double>(1);
    const bool ambiguous = std::max(e0, e1) < kAmbiguityRatio * std::max(std::min(e0, e1), 1e-9) ||
                           std::abs(e1 - e0) < kAmbiguityPixels;
    if (ambiguous && previous) {
      const Pose p0 = toPose(rvecs[0], tvecs[0]), p1 = toPose(rvecs[1], tvecs[1]);
      const double d0 = rotationAngle(previous->linear().transpose() * p0.linear());
      const double d1 = rotationAngle(previous->linear().transpose() * p1.linear());
      best = d1 < d0 ? 1 : 0;
    } else {
      best = e1 < e0 ? 1 : 0;
    }
  }
  ob.cMx = ObservedPose::fromImage(toPose(rvecs[static_cast<size_t>(best)], tvecs[static_cast<size_t>(best)]));
  ob.reprojection_error = errs.at<double>(best);
  ob.detected = ob.cMx.allFinite();
  ob.status = ob.detected ? MarkerStatus::Fresh : MarkerStatus::Lost;
  ob.markers_used = ob.detected ? 1 : 0;
  if (ob.detected) previous = ob.cMx.cMx();
  return ob;
}

}  // namespace reemvs
