#pragma once
// Sub-pixel corners of a marker's black square from its four edges: each side
// is located along its normal at many points (where the intensity crosses
// halfway between dark and bright), a line is fitted to them, and the corners are the
// intersections of adjacent lines.  A corner detector sees a few pixels round
// one corner; a side's line uses the whole side, which averages out the
// staircase of an image rendered without anti-aliasing.  Written here for the
// ArUco perception (its pose accuracy: README, "Perception, rendering, motors").
#include <array>
#include <opencv2/core.hpp>

namespace reemvs {

struct EdgeRefineParams {
  double side_from = 0.15, side_to = 0.85;  // the stretch of each side sampled (away from the corners)
  double spacing_px = 0.5;                  // between samples along a side ...
  int max_samples = 256;                    // ... and at most this many
  double search_px = 2.5;                   // along the normal, each way, at most ...
  double search_modules = 0.4;              // ... and at most this share of one module (side / 7)
  double step_px = 0.25;                    // sampling step along the normal
  double min_contrast = 40.0;               // grey levels between the profile's dark and bright ends
  int min_points = 6;                       // edge points a side needs
  double outlier_px = 0.75;                 // from the first line fit: points further are dropped
  double max_shift_px = 1.5;                // a refined corner further than this from its estimate: keep the estimate
};

// Refines `corners` (the quad in order round its border, as ArUco returns
// them) in place on the CV_8UC1 image `gray`.  Returns false, leaving them
// unchanged, when a side has too few edge points, a side is shorter than 8 px,
// or a corner would move more than max_shift_px.
bool refineQuadByEdges(const cv::Mat& gray, std::array<cv::Point2f, 4>& corners, const EdgeRefineParams& p = {});

}  // namespace reemvs
