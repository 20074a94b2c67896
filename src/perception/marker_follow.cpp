#include "reemvs/perception/marker_follow.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "edge_lines.hpp"
#include "reemvs/perception/edge_refine.hpp"
#include "reemvs/perception/marker_layout.hpp"

namespace reemvs {

namespace {

using edge_lines::distanceTo;
using edge_lines::fitLine;
using edge_lines::greyAt;
using edge_lines::intersect;
using edge_lines::Line;

// Where the profile along the outward normal crosses, rising, the middle of
// its range, at its steepest rise (offset from the profile's centre, px).
std::optional<double> risingEdge(const std::vector<double>& profile, double step, double min_contrast) {
  const auto [lo_it, hi_it] = std::minmax_element(profile.begin(), profile.end());
  if (*hi_it - *lo_it < min_contrast) return std::nullopt;
  const double mid = 0.5 * (*lo_it + *hi_it);
  const double half = 0.5 * static_cast<double>(profile.size() - 1);
  std::optional<double> at;
  double steepest = 0;
  for (size_t j = 0; j + 1 < profile.size(); ++j) {
    const double f0 = profile[j] - mid, f1 = profile[j + 1] - mid;
    if (!(f0 < 0 && f1 >= 0)) continue;  // rising through the middle: dark inside, bright outside
    const double rise = f1 - f0;
    if (rise <= steepest) continue;
    steepest = rise;
    at = (static_cast<double>(j) + f0 / (f0 - f1) - half) * step;
  }
  return at;
}

// The side from a to b, found again within `reach` of where it was: its line.
std::optional<Line> findSide(const cv::Mat& gray, const cv::Point2d& a, const cv::Point2d& b, const cv::Point2d& outward,
                             double reach, const FollowParams& p) {
  const int half = std::max(2, static_cast<int>(reach / p.step_px));
  std::vector<double> profile(static_cast<size_t>(2 * half + 1));
  std::vector<cv::Point2d> edge, kept;
  for (int k = 0; k < p.samples_per_side; ++k) {
    const double s = 0.2 + 0.6 * (k + 0.5) / p.samples_per_side;
    const cv::Point2d c = a + s * (b - a);
    bool inside = true;
    for (int u = -half; u <= half && inside; ++u) {
      const cv::Point2d q = c + (u * p.step_px) * outward;
      inside = greyAt(gray, q.x, q.y, profile[static_cast<size_t>(u + half)]);
    }
    if (!inside) return std::nullopt;  // the search would read outside the image
    if (const std::optional<double> u = risingEdge(profile, p.step_px, p.min_contrast)) edge.push_back(c + *u * outward);
  }
  const int needed = static_cast<int>(std::ceil(p.min_support * p.samples_per_side));
  if (static_cast<int>(edge.size()) < std::max(needed, 2)) return std::nullopt;
  const Line first = fitLine(edge);
  for (const auto& q : edge)
    if (distanceTo(first, q) <= p.outlier_px) kept.push_back(q);
  if (static_cast<int>(kept.size()) < std::max(needed, 2)) return std::nullopt;
  return fitLine(kept);
}

double shortestSide(const std::array<cv::Point2f, 4>& q) {
  double s = 1e300;
  for (size_t i = 0; i < 4; ++i) s = std::min<double>(s, cv::norm(q[(i + 1) % 4] - q[i]));
  return s;
}

}  // namespace

cv::Mat markerBits(int id) {
  const cv::Ptr<cv::aruco::Dictionary> dict = markerDictionary();
  return cv::aruco::Dictionary::getBitsFromByteList(dict->bytesList.rowRange(id, id + 1), dict->markerSize);
}

bool readsBackAs(const cv::Mat& gray, const std::array<cv::Point2f, 4>& corners, const cv::Mat& bits, const FollowParams& p) {
  const int n = bits.rows;  // the code's modules; the black square has n + 2
  const float side = static_cast<float>(n + 2);
  const cv::Point2f unit[4] = {{0, 0}, {side, 0}, {side, side}, {0, side}};
  const cv::Mat H = cv::getPerspectiveTransform(unit, corners.data());
  const double* h = H.ptr<double>();
  // A module's grey level: the mean of 3 x 3 points over its middle half.
  const auto module = [&](int row, int col, double& v) {
    double sum = 0;
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j) {
        const double u = col + 0.5 + 0.25 * j, w = row + 0.5 + 0.25 * i;
        const double z = h[6] * u + h[7] * w + h[8];
        double g = 0;
        if (!(std::abs(z) > 1e-12) || !greyAt(gray, (h[0] * u + h[1] * w + h[2]) / z, (h[3] * u + h[4] * w + h[5]) / z, g))
          return false;
        sum += g;
      }
    v = sum / 9.0;
    return true;
  };
  // Rows and columns -1 .. n + 2: the quiet zone; 0 and n + 1: the border; 1 .. n: the bits.
  std::vector<double> dark, bright;
  std::vector<std::pair<double, bool>> code;  // level, white expected
  for (int r = -1; r <= n + 2; ++r)
    for (int c = -1; c <= n + 2; ++c) {
      const bool quiet = r < 0 || c < 0 || r > n + 1 || c > n + 1;
      const bool border = !quiet && (r == 0 || c == 0 || r == n + 1 || c == n + 1);
      if (quiet && (r < 0 || r > n + 1) && (c < 0 || c > n + 1)) continue;  // the quiet zone's corners
      double v = 0;
      if (!module(r, c, v)) return false;
      if (quiet)
        bright.push_back(v);
      else if (border)
        dark.push_back(v);
      else
        code.emplace_back(v, bits.at<unsigned char>(r - 1, c - 1) != 0);
    }
  const auto mean = [](const std::vector<double>& x) {
    double s = 0;
    for (double v : x) s += v;
    return s / static_cast<double>(x.size());
  };
  const double lo = mean(dark), hi = mean(bright);
  if (hi - lo < p.min_contrast) return false;
  const double mid = 0.5 * (lo + hi), margin = p.decision_share * (hi - lo);
  const auto isDark = [&](double v) { return v < mid - margin; };
  const auto isBright = [&](double v) { return v > mid + margin; };
  return std::all_of(dark.begin(), dark.end(), isDark) && std::all_of(bright.begin(), bright.end(), isBright) &&
         std::all_of(code.begin(), code.end(), [&](const auto& m) { return m.second ? isBright(m.first) : isDark(m.first); });
}

std::optional<std::array<cv::Point2f, 4>> followMarker(const cv::Mat& gray, const std::array<cv::Point2f, 4>& predicted,
                                                       const cv::Mat& bits, const FollowParams& p) {
  CV_Assert(gray.type() == CV_8UC1);
  const double module_px = shortestSide(predicted) / (bits.rows + 2);
  if (!(module_px >= p.min_module_px)) return std::nullopt;
  const double reach = std::min(p.reach_px, p.reach_modules * module_px);
  // The quad's turning sense gives each side's outward normal.
  double area2 = 0;
  for (size_t i = 0; i < 4; ++i) area2 += predicted[i].x * predicted[(i + 1) % 4].y - predicted[(i + 1) % 4].x * predicted[i].y;
  const double sense = area2 > 0 ? -1.0 : 1.0;
  std::array<Line, 4> lines;
  for (size_t i = 0; i < 4; ++i) {
    const cv::Point2d a = predicted[i], b = predicted[(i + 1) % 4];
    const cv::Point2d d = (b - a) / cv::norm(b - a);
    const std::optional<Line> l = findSide(gray, a, b, sense * cv::Point2d(-d.y, d.x), reach, p);
    if (!l) return std::nullopt;
    lines[i] = *l;
  }
  std::array<cv::Point2f, 4> q;
  for (size_t i = 0; i < 4; ++i) {
    // Corner i joins side i-1 and side i.
    cv::Point2d c;
    if (!intersect(lines[(i + 3) % 4], lines[i], c)) return std::nullopt;
    if (cv::norm(c - cv::Point2d(predicted[i])) > 2.0 * reach) return std::nullopt;
    q[i] = cv::Point2f(static_cast<float>(c.x), static_cast<float>(c.y));
  }
  if (!refineQuadByEdges(gray, q) || !readsBackAs(gray, q, bits, p)) return std::nullopt;
  return q;
}

}  // namespace reemvs
