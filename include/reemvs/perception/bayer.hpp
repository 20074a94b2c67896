#pragma once
// The head camera's colour filter.  A single-chip colour camera,
// as REEM's Stingray F033C is, samples one colour per pixel through a Bayer
// filter (2 x 2 tiles of one red, two greens and one blue); the sensor's noise
// falls on those samples, one per pixel, and the driver interpolates the two
// colours each pixel lacks (demosaicing; bilinear here, as ROS image_proc's
// default) before the robot sees a colour image.  camera.bayer names the
// tile (none: three samples per pixel, an idealised 3-chip camera).
//
// With the lens and the rectification as one remap (lens.hpp), MosaicRemap
// interpolates straight onto the mosaic: one channel per pixel instead of
// three, equal to the bit to cv::remap followed by mosaic(), and adds the
// sensor's noise to each sample as it makes it.
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "reemvs/core/enum_names.hpp"
#include "reemvs/perception/image_params.hpp"

namespace reemvs {

struct NoiseFrame;  // sensor.hpp

// The BGR channel (0 blue, 1 green, 2 red) that pixel (row, col) samples; p not None.
int bayerChannel(BayerPattern p, int row, int col);

// raw(r, c) = bgr(r, c)[bayerChannel(p, r, c)]; bgr 8-bit, 3 channels.
void mosaic(const cv::Mat& bgr, cv::Mat& raw, BayerPattern p);

// The colour image (BGR) from the samples, each missing colour the mean of
// its nearest samples of that colour (bilinear).
void demosaic(const cv::Mat& raw, cv::Mat& bgr, BayerPattern p);

// A fixed-point remap (cv::convertMaps' CV_16SC2 map and its interpolation
// index, bilinear, black where a tap leaves the source) taken straight onto
// the mosaic.
class MosaicRemap {
 public:
  MosaicRemap() = default;  // empty: nothing to remap
  // map1, map2: cv::convertMaps(..., CV_16SC2) of a map into a source image of `source` size.
  MosaicRemap(const cv::Mat& map1, const cv::Mat& map2, cv::Size source, BayerPattern p);
  bool empty() const { return offset_.empty(); }
  // bgr: 8-bit, 3 channels, of the source's size; raw: 8-bit, 1 channel, the
  // map's size.  With `noise`, each sample gets the sensor's noise as it is
  // made (SensorNoise::addNoise on the mosaic gives the same image, one pass fewer).
  void apply(const cv::Mat& bgr, cv::Mat& raw, const NoiseFrame* noise = nullptr) const;

 private:
  cv::Size source_, size_;
  cv::Mat map1_, map2_;               // kept for the pixels next to the source's border
  std::vector<std::int32_t> offset_;  // per pixel: its top-left tap's byte in the source (0 at the border)
  std::vector<std::uint16_t> frac_;   // per pixel: cv::remap's interpolation index, 32 y + x (1/32 px)
  std::vector<std::int32_t> border_;  // pixels with a tap outside the source, done one by one
  BayerPattern pattern_ = BayerPattern::None;
};

}  // namespace reemvs
