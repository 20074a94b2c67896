#include "reemvs/perception/observation.hpp"

#include <algorithm>
#include <limits>

namespace reemvs {

const char* toString(PerceptionSource s) { return s == PerceptionSource::Aruco ? "aruco" : "ideal"; }

const char* toString(MarkerStatus s) {
  switch (s) {
    case MarkerStatus::Fresh: return "fresh";
    case MarkerStatus::Held: return "held";
    case MarkerStatus::Lost: return "lost";
  }
  return "?";
}

double borderMargin(const std::array<cv::Point2f, 4>& c, int width, int height) {
  double m = std::numeric_limits<double>::infinity();
  for (const auto& p : c) {
    m = std::min({m, static_cast<double>(p.x), static_cast<double>(p.y), width - 1.0 - p.x, height - 1.0 - p.y});
  }
  return m;
}

}  // namespace reemvs
