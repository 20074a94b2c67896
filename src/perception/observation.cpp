#include "reemvs/perception/observation.hpp"

#include <algorithm>
#include <limits>

namespace reemvs {

double borderMargin(const std::array<cv::Point2f, 4>& c, int width, int height) {
  double m = std::numeric_limits<double>::infinity();
  for (const auto& p : c) {
    m = std::min({m, static_cast<double>(p.x), static_cast<double>(p.y), width - 1.0 - p.x, height - 1.0 - p.y});
  }
  return m;
}

}  // namespace reemvs
