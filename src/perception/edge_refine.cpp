#include "reemvs/perception/edge_refine.hpp"

#include "edge_lines.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace reemvs {

using edge_lines::distanceTo;
using edge_lines::fitLine;
using edge_lines::intersect;
using edge_lines::Line;

bool refineQuadByEdges(const cv::Mat& gray, std::array<cv::Point2f, 4>& corners, const EdgeRefineParams& p) {
  CV_Assert(gray.type() == CV_8UC1);
  std::array<Line, 4> lines;
  std::vector<double> profile;
  std::vector<cv::Point2d> edge, kept;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d a = corners[static_cast<size_t>(i)], b = corners[static_cast<size_t>((i + 1) % 4)];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    if (len < 8.0) return false;
    const cv::Point2d d = (b - a) / len, n(-d.y, d.x);
    // The search stays within one module of the edge: inside is the black
    // border (one module), then the code's bits; outside the white quiet zone.
    const double reach = std::min(p.search_px, p.search_modules * len / 7.0);
    const int half = std::max(2, static_cast<int>(reach / p.step_px));
    // Half a pixel apart, so that the samples meet every phase of an aliased
    // side's staircase (1.4 px long at 45 deg) instead of a few; on the rig
    // this halved the median translation error against samples 2 px apart.
    const int samples = std::clamp(static_cast<int>((p.side_to - p.side_from) * len / p.spacing_px), 8, p.max_samples);
    edge.clear();
    for (int k = 0; k < samples; ++k) {
      const double s = p.side_from + (p.side_to - p.side_from) * (k + 0.5) / samples;
      const cv::Point2d c = a + s * len * d;
      profile.assign(static_cast<size_t>(2 * half + 1), 0.0);
      bool inside = true;
      for (int u = -half; u <= half && inside; ++u) {
        const cv::Point2d q = c + (u * p.step_px) * n;
        inside = edge_lines::greyAt(gray, q.x, q.y, profile[static_cast<size_t>(u + half)]);
      }
      if (!inside) continue;
      // The edge is where the profile crosses halfway between its dark and
      // bright levels (the middle of the ramp that an aliased or blurred step
      // leaves); of several crossings, the one at the steepest change.
      const auto [lo_it, hi_it] = std::minmax_element(profile.begin(), profile.end());
      const double lo = *lo_it, hi = *hi_it;
      if (hi - lo < p.min_contrast) continue;
      const double mid = 0.5 * (lo + hi);
      double u_best = 0, steepest = -1;
      for (size_t j = 0; j + 1 < profile.size(); ++j) {
        const double f0 = profile[j] - mid, f1 = profile[j + 1] - mid;
        if ((f0 < 0) == (f1 < 0) || f0 == f1) continue;
        const double slope = std::abs(f1 - f0);
        if (slope <= steepest) continue;
        steepest = slope;
        u_best = (static_cast<double>(j) + f0 / (f0 - f1) - half) * p.step_px;
      }
      if (steepest < 0) continue;
      edge.push_back(c + u_best * n);
    }
    if (static_cast<int>(edge.size()) < p.min_points) return false;
    // Fit, drop the points off the line (a bit's edge, a smudge), fit again.
    Line line = fitLine(edge);
    kept.clear();
    for (const auto& q : edge)
      if (distanceTo(line, q) <= p.outlier_px) kept.push_back(q);
    if (static_cast<int>(kept.size()) < p.min_points) return false;
    lines[static_cast<size_t>(i)] = fitLine(kept);
  }
  std::array<cv::Point2f, 4> refined;
  for (int i = 0; i < 4; ++i) {
    // Corner i joins side i-1 (from corner i-1 to i) and side i (from i to i+1).
    cv::Point2d c;
    if (!intersect(lines[static_cast<size_t>((i + 3) % 4)], lines[static_cast<size_t>(i)], c)) return false;
    const cv::Point2f old = corners[static_cast<size_t>(i)];
    if (std::hypot(c.x - old.x, c.y - old.y) > p.max_shift_px) return false;
    refined[static_cast<size_t>(i)] = cv::Point2f(static_cast<float>(c.x), static_cast<float>(c.y));
  }
  corners = refined;
  return true;
}

}  // namespace reemvs
