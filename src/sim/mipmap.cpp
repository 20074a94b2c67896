#include "mipmap.hpp"

#include <algorithm>
#include <cmath>

namespace reemvs {

namespace {

// A reduction along one axis from src texels to max(1, src / 2) with exact weights (mipmap.hpp).
bool exactReduction(int src) {
  const int dst = std::max(1, src / 2);
  return src == 1 || src % 2 == 0 || (dst <= 128 && (dst & (dst - 1)) == 0);
}

// The bilinear tap of texel centre i of a dst-wide level on its src-wide
// parent: the first texel, and the second's weight in 256ths.
void tap(int i, int dst, int src, int& first, int& weight) {
  const double s = (i + 0.5) * src / dst - 0.5;
  first = static_cast<int>(std::floor(s));
  weight = static_cast<int>(std::lround((s - first) * 256.0));
}

}  // namespace

bool exactMipmapChain(int w, int h) {
  if (w < 1 || h < 1) return false;
  for (; w > 1 || h > 1; w = std::max(1, w / 2), h = std::max(1, h / 2))
    if (!exactReduction(w) || !exactReduction(h)) return false;
  return true;
}

std::vector<unsigned char> nextMipmapLevel(const unsigned char* rgb, int w, int h, int& nw, int& nh) {
  nw = std::max(1, w / 2);
  nh = std::max(1, h / 2);
  std::vector<unsigned char> out(static_cast<size_t>(nw) * nh * 3);
  const auto lerp = [](int a, int b, int weight) { return (a * (256 - weight) + b * weight + 128) >> 8; };
  const auto at = [&](int x, int y, int k) { return static_cast<int>(rgb[(static_cast<size_t>(y) * w + x) * 3 + k]); };
  for (int y = 0; y < nh; ++y) {
    int y0, wy;
    tap(y, nh, h, y0, wy);
    const int ya = std::clamp(y0, 0, h - 1), yb = std::clamp(y0 + 1, 0, h - 1);
    for (int x = 0; x < nw; ++x) {
      int x0, wx;
      tap(x, nw, w, x0, wx);
      const int xa = std::clamp(x0, 0, w - 1), xb = std::clamp(x0 + 1, 0, w - 1);
      for (int k = 0; k < 3; ++k) {
        const int top = lerp(at(xa, ya, k), at(xb, ya, k), wx), bottom = lerp(at(xa, yb, k), at(xb, yb, k), wx);
        out[(static_cast<size_t>(y) * nw + x) * 3 + k] = static_cast<unsigned char>(lerp(top, bottom, wy));
      }
    }
  }
  return out;
}

}  // namespace reemvs
