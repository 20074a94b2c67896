#include "reemvs/perception/bayer.hpp"

#include <array>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "reemvs/perception/sensor.hpp"

namespace reemvs {

namespace {
constexpr int kBlue = 0, kGreen = 1, kRed = 2;

// The tile's four channels, row-major.
std::array<int, 4> tile(BayerPattern p) {
  switch (p) {
    case BayerPattern::RGGB: return {kRed, kGreen, kGreen, kBlue};
    case BayerPattern::BGGR: return {kBlue, kGreen, kGreen, kRed};
    case BayerPattern::GRBG: return {kGreen, kRed, kBlue, kGreen};
    case BayerPattern::GBRG: return {kGreen, kBlue, kRed, kGreen};
    case BayerPattern::None: break;
  }
  throw std::invalid_argument("Bayer: no pattern");
}

// OpenCV names a Bayer conversion by the second row's second and third
// pixels, so its "BG" is the tile R G / G B (the test Bayer.DemosaicKeepsAFlatColour holds it).
int demosaicCode(BayerPattern p) {
  switch (p) {
    case BayerPattern::RGGB: return cv::COLOR_BayerBG2BGR;
    case BayerPattern::BGGR: return cv::COLOR_BayerRG2BGR;
    case BayerPattern::GRBG: return cv::COLOR_BayerGB2BGR;
    case BayerPattern::GBRG: return cv::COLOR_BayerGR2BGR;
    case BayerPattern::None: break;
  }
  throw std::invalid_argument("Bayer: no pattern");
}

// cv::remap's bilinear rule in 8 bits with 1/32 px weights: the four taps
// weighted (32 - fx)(32 - fy), fx (32 - fy), (32 - fx) fy, fx fy (sum 1024),
// rounded; written as two lerps, which is the same integer.
inline std::uint8_t bilinear(int a, int b, int c, int d, int fx, int fy) {
  const int top = a * 32 + (b - a) * fx, bottom = c * 32 + (d - c) * fx;
  return static_cast<std::uint8_t>((top * 32 + (bottom - top) * fy + 512) >> 10);
}
}  // namespace

int bayerChannel(BayerPattern p, int row, int col) {
  return tile(p)[static_cast<size_t>((row & 1) * 2 + (col & 1))];
}

void mosaic(const cv::Mat& bgr, cv::Mat& raw, BayerPattern p) {
  if (bgr.type() != CV_8UC3) throw std::invalid_argument("mosaic: an 8-bit BGR image");
  const std::array<int, 4> t = tile(p);
  raw.create(bgr.size(), CV_8UC1);
  for (int r = 0; r < bgr.rows; ++r) {
    const std::uint8_t* in = bgr.ptr<std::uint8_t>(r);
    std::uint8_t* out = raw.ptr<std::uint8_t>(r);
    const int even = t[static_cast<size_t>((r & 1) * 2)], odd = t[static_cast<size_t>((r & 1) * 2 + 1)];
    int c = 0;
    for (; c + 1 < bgr.cols; c += 2) {
      out[c] = in[3 * c + even];
      out[c + 1] = in[3 * c + 3 + odd];
    }
    if (c < bgr.cols) out[c] = in[3 * c + even];
  }
}

void demosaic(const cv::Mat& raw, cv::Mat& bgr, BayerPattern p) {
  if (raw.type() != CV_8UC1) throw std::invalid_argument("demosaic: an 8-bit mosaic");
  cv::cvtColor(raw, bgr, demosaicCode(p));
}

MosaicRemap::MosaicRemap(const cv::Mat& map1, const cv::Mat& map2, cv::Size source, BayerPattern p)
    : source_(source), size_(map1.size()), map1_(map1), map2_(map2), pattern_(p) {
  if (map1.type() != CV_16SC2 || map2.type() != CV_16UC1 || map2.size() != map1.size())
    throw std::invalid_argument("MosaicRemap: cv::convertMaps' CV_16SC2 map and its CV_16UC1 index");
  const std::array<int, 4> t = tile(p);
  const std::size_t n = static_cast<std::size_t>(size_.area());
  offset_.assign(n, 0);
  frac_.assign(n, 0);
  const std::int64_t step = 3 * static_cast<std::int64_t>(source.width);
  for (int r = 0; r < size_.height; ++r) {
    const short* xy = map1.ptr<short>(r);
    const std::uint16_t* f = map2.ptr<std::uint16_t>(r);
    for (int c = 0; c < size_.width; ++c) {
      const int x0 = xy[2 * c], y0 = xy[2 * c + 1];
      const std::size_t i = static_cast<std::size_t>(r) * static_cast<std::size_t>(size_.width) + static_cast<std::size_t>(c);
      if (x0 < 0 || y0 < 0 || x0 + 1 >= source.width || y0 + 1 >= source.height) {
        border_.push_back(static_cast<std::int32_t>(i));
        continue;
      }
      offset_[i] = static_cast<std::int32_t>(y0 * step + 3 * x0 + t[static_cast<size_t>((r & 1) * 2 + (c & 1))]);
      frac_[i] = f[c];
    }
  }
}

void MosaicRemap::apply(const cv::Mat& bgr, cv::Mat& raw, const NoiseFrame* noise) const {
  if (bgr.type() != CV_8UC3 || bgr.size() != source_ || !bgr.isContinuous())
    throw std::invalid_argument("MosaicRemap: a continuous 8-bit BGR image of the map's source size");
  raw.create(size_, CV_8UC1);
  const std::uint8_t* src = bgr.data;
  const std::size_t step = bgr.step[0];
  const int w = size_.width;
  cv::parallel_for_(cv::Range(0, size_.height), [&](const cv::Range& rows) {
    for (int r = rows.start; r < rows.end; ++r) {
      std::uint8_t* out = raw.ptr<std::uint8_t>(r);
      const std::int32_t* off = offset_.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(w);
      const std::uint16_t* fr = frac_.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(w);
      const auto sample = [&](int c) {
        const std::uint8_t* a = src + off[c];
        return bilinear(a[0], a[3], a[step], a[step + 3], fr[c] & 31, fr[c] >> 5);
      };
      for (int c = 0; c < w; ++c) out[c] = sample(c);
      if (noise) noise->addToRow(out, out, w, r);  // while the row is in the cache
    }
  });
  // Next to the border, a tap outside the source reads black.
  const std::array<int, 4> t = tile(pattern_);
  for (const std::int32_t i : border_) {
    const int r = i / w, c = i % w;
    const short* xy = map1_.ptr<short>(r) + 2 * c;
    const int f = map2_.ptr<std::uint16_t>(r)[c];
    const int ch = t[static_cast<size_t>((r & 1) * 2 + (c & 1))];
    const auto at = [&](int x, int y) -> int {
      return x >= 0 && y >= 0 && x < source_.width && y < source_.height ? bgr.ptr<std::uint8_t>(y)[3 * x + ch] : 0;
    };
    const int x0 = xy[0], y0 = xy[1];
    const std::uint8_t v = bilinear(at(x0, y0), at(x0 + 1, y0), at(x0, y0 + 1), at(x0 + 1, y0 + 1), f & 31, f >> 5);
    raw.ptr<std::uint8_t>(r)[c] = noise ? noise->add(v, noise->row(r)[c]) : v;
  }
}

}  // namespace reemvs
