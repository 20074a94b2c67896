#pragma once
// Following a marker from one image to the next without ArUco's candidate
// search (issue 33: "a cheaper detector").  At 25 Hz a marker moves a few
// pixels between images, so its new corners are found from where they were:
//
//  1. each side of the black square is looked for along its normal, within
//     FollowParams::reach of where it was, as the one dark-to-bright edge
//     (inside to outside; the border's inner edge and the bits' edges run
//     the other way or lie further in), at samples along its middle; a line
//     is fitted to them, and most samples must agree with it;
//  2. the corners, the lines' intersections, are refined from the sides'
//     edges exactly as after a search (edge_refine.hpp), so that a followed
//     marker's corners are as accurate as a found one's;
//  3. the marker is read back through the homography of those corners: every
//     border module dark, every module of the quiet zone round it bright, and
//     each of the 25 bits the expected id's, each by a margin.  Anything over
//     the marker (a hand entering it, a box in front of it) breaks one of
//     these, and the caller searches the image as ArUco does.
//
// Written here for the ArUco perception (aruco_perception.hpp); its accuracy
// against the search: tests/perception (Follow.*).
#include <array>
#include <opencv2/core.hpp>
#include <optional>

namespace reemvs {

struct FollowParams {
  // The side search along the normal, each way: at most this share of one
  // module (the quiet zone is one module wide, and beyond it the next
  // dark-to-bright edge may be anything), and at most reach_px.
  double reach_modules = 0.8;
  double reach_px = 8.0;
  double step_px = 0.5;          // along the normal
  int samples_per_side = 16;     // spread over the middle of each side (its 20-80 %)
  double min_support = 0.75;     // share of a side's samples that must find the edge, on the line
  double outlier_px = 1.0;       // from the first line fit: samples further do not support it
  double min_contrast = 40.0;    // grey levels between dark and bright (edge_refine.hpp's)
  double min_module_px = 2.0;    // a smaller marker is not followed (its modules cannot be read back)
  // A module read back must lie this share of the dark-to-bright contrast
  // beyond the middle level, on its side (a module half covered does not).
  double decision_share = 0.25;
};

// The 5 x 5 bits of marker `id` (1: white), as the texture draws them, in
// the corner order ArUco returns (corner 0 the code's top-left).
cv::Mat markerBits(int id);

// The corners of the marker with `bits` found again in the CV_8UC1 image
// `gray` from `predicted` (where they are expected, in gray's coordinates,
// in ArUco's order), or nothing when they cannot be vouched for (a side not
// found, a module read back wrong, a sample outside `gray`).
std::optional<std::array<cv::Point2f, 4>> followMarker(const cv::Mat& gray, const std::array<cv::Point2f, 4>& predicted,
                                                       const cv::Mat& bits, const FollowParams& p = {});

// The test of step 3 alone: the marker with `bits` reads back from `gray` at
// `corners` (border dark, quiet zone bright, every bit right).
bool readsBackAs(const cv::Mat& gray, const std::array<cv::Point2f, 4>& corners, const cv::Mat& bits,
                 const FollowParams& p = {});

}  // namespace reemvs
