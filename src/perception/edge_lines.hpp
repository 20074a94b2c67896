#pragma once
// Grey levels and straight edges, for the corner refinement (edge_refine.cpp)
// and the marker follower (marker_follow.cpp): one definition of each.
#include <cmath>
#include <opencv2/core.hpp>
#include <vector>

namespace reemvs::edge_lines {

// Bilinear grey level of the CV_8UC1 image g at (x, y); false outside its interior.
inline bool greyAt(const cv::Mat& g, double x, double y, double& v) {
  if (!(x >= 0 && y >= 0 && x < g.cols - 1 && y < g.rows - 1)) return false;
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const double fx = x - x0, fy = y - y0;
  const unsigned char* r0 = g.ptr<unsigned char>(y0) + x0;
  const unsigned char* r1 = g.ptr<unsigned char>(y0 + 1) + x0;
  v = (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]);
  return true;
}

// A line as a point and a unit direction.
struct Line {
  cv::Point2d p, d;
};

// Total least squares, in double and about the points' mean (so that a shift
// of the image shifts the line exactly): the direction of largest spread.
inline Line fitLine(const std::vector<cv::Point2d>& pts) {
  cv::Point2d m(0, 0);
  for (const auto& q : pts) m += q;
  m /= static_cast<double>(pts.size());
  double sxx = 0, sxy = 0, syy = 0;
  for (const auto& q : pts) {
    const cv::Point2d e = q - m;
    sxx += e.x * e.x, sxy += e.x * e.y, syy += e.y * e.y;
  }
  const double angle = 0.5 * std::atan2(2 * sxy, sxx - syy);
  return {m, cv::Point2d(std::cos(angle), std::sin(angle))};
}

inline double distanceTo(const Line& l, const cv::Point2d& q) {
  const cv::Point2d e = q - l.p;
  return std::abs(e.x * l.d.y - e.y * l.d.x);
}

// The lines' intersection; false when they are near-parallel (no reliable corner).
inline bool intersect(const Line& a, const Line& b, cv::Point2d& out) {
  const double den = a.d.x * b.d.y - a.d.y * b.d.x;
  if (std::abs(den) < 1e-3) return false;
  const cv::Point2d w = b.p - a.p;
  out = a.p + ((w.x * b.d.y - w.y * b.d.x) / den) * a.d;
  return true;
}

}  // namespace reemvs::edge_lines
