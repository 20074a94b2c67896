#pragma once
// ArUco detection and marker pose on a rendered head-camera image, as the
// 2013 system did with aruco_ros: OpenCV 4.6 contrib aruco with sub-pixel
// corner refinement, pose by solvePnP (SOLVEPNP_IPPE_SQUARE).
//
// Corner refinement: SUBPIX with a 2 px window (cornerRefinementWinSize).
// Measured on rendered plates (tests/perception, 50 poses per marker, tilts to
// 60 deg, 0.4-1.2 m): OpenCV's default 5 px window reaches across the 1-module
// quiet zone to the plate's outer corner on oblique views (median translation
// error 1.4 % of the distance, outliers of tens of degrees); 2 px gives
// 0.47-0.58 %.  CORNER_REFINE_APRILTAG was more accurate (0.14 %) but missed 3
// of 50 object poses and let the pose flip in the 200-frame sequence test.
//
// Planar ambiguity: IPPE returns the two poses of a square.  When both explain
// the corners (reprojection errors within kAmbiguityRatio of each other, or
// within kAmbiguityPixels: with sub-pixel corners both errors are tiny and
// their ratio is noise), the one whose rotation is nearer the previous
// estimate of that marker is kept, so the pose does not flip between frames
// when the marker is seen nearly face-on.
//
// A hand marker set (marker_layout.hpp): each member seen is solved as
// above; one seen gives the hand pose cMm = cMx xMm through its pose in {m};
// several seen are fused by one least-squares pose over all their corners,
// expressed in {m} (solvePnP's Levenberg-Marquardt, started from the member
// with the smallest reprojection error): the pose that best explains every
// corner seen, each weighted alike, so a marker seen large and square-on
// pulls as much as its corners' accuracy earns it.  With a set, a member is
// not used when seen beyond its gate (markers.hpp's memberGateDeg): 70 deg
// from its normal for a member as large as the primary plate (the primary
// and the lower plate; perception.set_plate_gate_deg), 60 deg for a smaller
// one (the dorsal marker); or when its corners fit the square worse than
// kMaxSetReprojectionPx: a plate partly hidden (the dorsal marker under the
// overhang of the paper's plate, seen from above) is still found by ArUco
// with displaced corners, and gave hand poses 3.5 cm off on which the servo
// converged (robustness campaign, draw 44: 0.72-1.27 px against 0.000-0.01 px
// for the markers seen whole).  With a set the lid is held to the same fit:
// under the chest's edge it was found at 1.5-1.6 px and its pose 23 mm off
// (hard.yaml --seed 43 draw 18, a run converged on detections that far from
// the goal in truth), where whole lids fit to 0.01-0.03 px (median; 0.1 px at
// most over the last 10 s of eight converged draws).  The gates, measured on 6,000 rendered poses
// of the hand (the wrist over its range, each member alone, corners within
// kMaxSetReprojectionPx; docs/measurements.md, session 21): the two large
// plates' hand pose has translation error p95 0.010-0.042 % of the distance
// at 45-65 deg of incidence, 0.12-0.14 % at 65-70 deg (2 of 302 poses beyond
// 1 %), 0.79-0.85 % at 70-75 deg (8 of 268 beyond 1 %); the dorsal marker's
// (6 cm instead of 8 cm, seen past the plate's edge) has p95 0.9-2.5 % at
// every incidence from 45 deg, so it keeps the 60 deg of the first gate (the
// rig's accuracy figures hold to 60 deg of tilt; that gate took the set's p95
// translation error on the hand rig from 0.76 % to 0.14 %).  On hard.yaml,
// four seeds, the plates' 70 deg took the feasible draws' success from 91 /
// 102 to 97 / 103 with no run converged beyond 5 mm in truth: five of the
// runs that had converged on the hand's memory, their plate at 60-68 deg at
// the goal, converged on detections.  The set has other faces for the views
// a gate refuses, and the controller's hand memory bridges images with none.
// The single plate (the paper) keeps every detection.
#include <array>
#include <map>
#include <opencv2/aruco.hpp>
#include <optional>

#include "reemvs/perception/detector.hpp"
#include "reemvs/perception/marker_layout.hpp"
#include "reemvs/perception/observation.hpp"
#include "reemvs/sim/camera.hpp"

namespace reemvs {

class ArucoPerception : public Detector {
 public:
  // Two IPPE solutions whose reprojection errors are within this ratio count as ambiguous.
  static constexpr double kAmbiguityRatio = 1.5;
  // ... or whose errors differ by less than this (px): about the corner noise on rendered images.
  static constexpr double kAmbiguityPixels = 0.5;
  // Search region: the previous image's box around both markers, grown on each
  // side by this share of its size plus kRoiMarginPx (at 25 Hz a marker moves a
  // few px per image at the 0.2 rad/s velocity bound).
  static constexpr double kRoiGrowth = 0.25;
  static constexpr int kRoiMarginPx = 24;

  // A member of a hand marker set whose RMS corner reprojection error
  // exceeds this (px) is not used (see above), nor one beyond its gate
  // (markers.hpp's memberGateDeg); with a set, the lid is held to it too.
  static constexpr double kMaxSetReprojectionPx = 0.3;
  // Following (setFollowing): with a hand marker set, the search runs on
  // every this-many-th image all the same, so that a face that turns into
  // view is taken within 0.2 s at 25 Hz (one marker followed meanwhile).
  static constexpr int kSearchEveryFrames = 5;

  ArucoPerception(const CameraIntrinsics& K, const HandMarkerSet& hand, const MarkerSpec& object);

  // Detect both markers in a BGR image taken at `stamp`.  A marker not found
  // (or partly outside, or occluded) comes back with detected = false.
  Observations detect(const cv::Mat& bgr, double stamp) override;

  // Forget the previous estimates (the ambiguity memory and the search region).
  void reset() override;
  // detect() in two halves, for a camera that renders only the search region
  // (run/head_camera.cpp): detect(img) is detectInSearchRegion(img), or, when
  // that gives nothing, detectInWholeImage(img) (which keeps the markers the
  // first half followed in the same image, by its stamp).
  // The part of the next image searched first (nothing: the whole image is).
  std::optional<cv::Rect> searchRegion(cv::Size image) const;
  // Both markers found in the search region (reading no pixel outside it), or
  // nothing when either is not found there (the markers it followed are then
  // held for detectInWholeImage on the same image, by its stamp; nothing else
  // is remembered).  Counts regionOfInterestHits when it gives both.
  std::optional<Observations> detectInSearchRegion(const cv::Mat& bgr, double stamp);
  // The whole image searched.
  Observations detectInWholeImage(const cv::Mat& bgr, double stamp);
  // bgr(roi) searched alone (reading no pixel outside it), whatever is found
  // there: for a caller that knows where the markers are (ideal perception's
  // frames in ArUco's bands, run/head_camera.cpp).
  Observations detectInRegion(const cv::Mat& bgr, const cv::Rect& roi, double stamp);
  // `box` grown as the search region grows the previous markers' box (by
  // kRoiGrowth of its size and kRoiMarginPx on each side), inside the image.
  static cv::Rect grown(const cv::Rect& box, cv::Size image);
  // Search first around where both markers were in the previous image (on by
  // default; the whole image when either is not found there).
  void setRegionOfInterest(bool enabled) { roi_enabled_ = enabled; }
  int regionOfInterestHits() const { return roi_hits_; }
  // Refine the markers' corners from their sides' edges (edge_refine.hpp; on
  // by default); off leaves ArUco's SUBPIX corners, for comparison, and
  // turns following off.
  void setEdgeRefinement(bool enabled) { edge_refine_ = enabled; }
  // Follow the markers of the previous image from their corners, moved as
  // they moved between the two images before (marker_follow.hpp), before
  // searching (on by default; scenario key perception.follow_markers).  Used
  // in the search region only, each marker on its own: when every marker of
  // the previous image is followed (and, with a set, its gates take the
  // faces), the search is skipped; otherwise the region is searched for the
  // others, and a marker followed is kept (the search never replaces it).
  void setFollowing(bool enabled) { follow_ = enabled; }
  // The gate of the set's members as large as the primary plate (deg; see
  // above, scenario key perception.set_plate_gate_deg; kSetPlateGateDeg by default).
  void setPlateGateDeg(double deg) { plate_gate_deg_ = deg; }
  int followedImages() const { return follow_hits_; }
  const CameraIntrinsics& intrinsics() const { return K_; }

 private:
  MarkerObservation estimate(int id, double side, const std::vector<cv::Point2f>& corners, double stamp,
                             std::optional<Pose>& previous);
  // Detect in bgr(roi) into corners_/ids_ (full-image coordinates); true if
  // the object and a hand marker were found.
  bool findBoth(const cv::Mat& bgr, const cv::Rect& roi);
  // findBoth's search on gray_, already bgr(roi) in grey, for an image of size `image`.
  bool searchGrey(cv::Size image, const cv::Rect& roi);
  // The previous image's markers followed (setFollowing) on gray_ (bgr(roi)
  // in grey), each on its own: those followed into corners / ids
  // (full-image corners); true if every one was.
  bool followEach(const cv::Rect& roi, std::vector<std::vector<cv::Point2f>>& corners, std::vector<int>& ids);
  // The markers followed in this image put first in corners_/ids_ (after a
  // search), each replacing whatever the search found for its id: a search
  // never takes back a marker followed.
  void keepFollowed(const std::vector<std::vector<cv::Point2f>>& corners, const std::vector<int>& ids);
  // corners_/ids_ hold the object and a member of the hand's set.
  bool foundBoth() const;
  // The markers detectInSearchRegion followed in the image of pending_stamp_
  // when the region did not hold both: kept by detectInWholeImage on that image.
  std::vector<std::vector<cv::Point2f>> pending_corners_;
  std::vector<int> pending_ids_;
  std::optional<double> pending_stamp_;
  void toGrey(const cv::Mat& bgr, const cv::Rect& roi);
  bool wanted(int id) const { return id == object_.id || hand_.find(id) >= 0; }
  // The observations from the markers findBoth found, remembered for the next image.
  Observations observationsFound(double stamp);
  // The hand observation from the members seen (index into hand_.members, observation).
  MarkerObservation fuseHand(const std::vector<std::pair<int, MarkerObservation>>& seen, double stamp) const;

  CameraIntrinsics K_;
  HandMarkerSet hand_;
  MarkerSpec object_;
  cv::Ptr<cv::aruco::Dictionary> dictionary_;
  cv::Ptr<cv::aruco::DetectorParameters> params_;
  std::map<int, std::optional<Pose>> previous_;  // by id: the last estimate (the ambiguity memory)
  cv::Mat gray_;
  std::vector<std::vector<cv::Point2f>> corners_, rejected_;
  std::vector<int> ids_;
  double min_perimeter_rate_ = 0, max_perimeter_rate_ = 0;  // the whole frame's (OpenCV's defaults)
  bool roi_enabled_ = true;
  bool edge_refine_ = true;
  cv::Rect last_box_;
  int roi_hits_ = 0;
  // The markers used in the previous image (both found), by id: their
  // corners and how far each moved since the image before.
  struct Followed {
    std::array<cv::Point2f, 4> corners, motion;
  };
  std::map<int, Followed> followed_;
  std::map<int, cv::Mat> bits_;  // by id: the code to read back (marker_follow.hpp)
  bool follow_ = true;
  double plate_gate_deg_ = kSetPlateGateDeg;
  int frames_followed_ = 0;  // images followed since the last search
  int follow_hits_ = 0;
};

}  // namespace reemvs
