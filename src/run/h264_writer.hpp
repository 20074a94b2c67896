#pragma once
// An H.264 MP4 writer on libavcodec/libavformat, with x264's speed preset
// under our control.  OpenCV 4.6's VideoWriter encodes with x264's "medium"
// preset and offers no way to change it (OPENCV_FFMPEG_WRITER_OPTIONS does not
// reach the encoder: the stream still said cabac=1 ref=3 subme=7).  Measured
// with ffmpeg on 51 frames of a run (1296 x 492, one thread): medium 17 ms of
// CPU per frame, veryfast 9, superfast 6.7, ultrafast 4.7 - and on two cores
// the encoder competes with the software rasteriser.  `reemvs bench`, six runs
// each: superfast gave a video run 0.56-0.59 of the real-time factor without
// video, veryfast 0.47-0.60, OpenCV's writer 0.39-0.45; superfast's files are
// about twice veryfast's (1.9 MB for 10 s of pregrasp).
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

struct AVFormatContext;
struct AVCodecContext;
struct AVStream;
struct AVFrame;
struct AVPacket;

namespace reemvs {

struct H264Options {
  std::string preset = "superfast";  // x264 preset (see above)
  int crf = 23;                     // x264's default quality
  int threads = 0;                   // encoder threads (0: the encoder chooses)
};

class H264Writer {
 public:
  // Opens `path` for BGR frames of `size` (width and height even, as 4:2:0
  // needs) at `fps`.  Throws std::runtime_error naming the file and libav's error.
  H264Writer(const std::filesystem::path& path, cv::Size size, double fps, const H264Options& opt = {});
  ~H264Writer();  // closes if close() was not called (errors then are swallowed)
  H264Writer(const H264Writer&) = delete;
  H264Writer& operator=(const H264Writer&) = delete;

  // Encodes one CV_8UC3 BGR frame of the writer's size (may be a view).
  void write(const cv::Mat& bgr);
  // Flushes the encoder and writes the MP4 index.  Idempotent.
  void close();
  long frames() const { return pts_; }

 private:
  void drain(bool flushing);
  void release();
  [[noreturn]] void fail(const std::string& what, int err) const;

  std::filesystem::path path_;
  cv::Size size_;
  AVFormatContext* fmt_ = nullptr;
  AVCodecContext* enc_ = nullptr;
  AVStream* stream_ = nullptr;
  AVFrame* frame_ = nullptr;
  AVPacket* packet_ = nullptr;
  cv::Mat i420_;  // the frame in YUV 4:2:0, planes one after another (OpenCV's layout)
  long pts_ = 0;
  bool header_written_ = false, closed_ = false;
};

}  // namespace reemvs
