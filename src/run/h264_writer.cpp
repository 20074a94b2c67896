#include "h264_writer.hpp"

#include "reemvs/core/errors.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
}

#include <algorithm>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace reemvs {

void H264Writer::fail(const std::string& what, int err) const {
  std::string msg = path_.string() + ": " + what;
  if (err < 0) {
    char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
    av_strerror(err, buf, sizeof buf);
    msg += std::string(": ") + buf;
  }
  throw OutputError(msg);  // the video file could not be made or written
}

H264Writer::H264Writer(const std::filesystem::path& path, cv::Size size, double fps, const H264Options& opt)
    : path_(path), size_(size) {
  av_log_set_level(AV_LOG_ERROR);  // x264's and the muxer's statistics are not ours to print
  try {
    if (size.width <= 0 || size.height <= 0 || size.width % 2 || size.height % 2)
      fail("video size " + std::to_string(size.width) + "x" + std::to_string(size.height) + " must be even", 0);
    if (!(fps > 0)) fail("video frame rate must be positive", 0);
    int err = avformat_alloc_output_context2(&fmt_, nullptr, "mp4", path.string().c_str());
    if (err < 0 || !fmt_) fail("cannot create an MP4 container", err);
    const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
    if (!codec) codec = avcodec_find_encoder(AV_CODEC_ID_H264);
    if (!codec) fail("no H.264 encoder in this libavcodec", 0);
    stream_ = avformat_new_stream(fmt_, nullptr);
    enc_ = avcodec_alloc_context3(codec);
    if (!stream_ || !enc_) fail("out of memory", 0);
    enc_->width = size.width;
    enc_->height = size.height;
    enc_->pix_fmt = AV_PIX_FMT_YUV420P;
    // What the conversion below produces: BT.601 matrix, limited range; tagged
    // so that players do not guess.
    enc_->colorspace = AVCOL_SPC_SMPTE170M;
    enc_->color_range = AVCOL_RANGE_MPEG;
    enc_->framerate = av_d2q(fps, 100000);
    enc_->time_base = av_inv_q(enc_->framerate);
    enc_->gop_size = std::max(1, static_cast<int>(fps + 0.5));  // a key frame each second: seekable
    enc_->thread_count = opt.threads;
    if (fmt_->oformat->flags & AVFMT_GLOBALHEADER) enc_->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    if (std::string(codec->name) == "libx264") {
      av_opt_set(enc_->priv_data, "preset", opt.preset.c_str(), 0);
      av_opt_set_int(enc_->priv_data, "crf", opt.crf, 0);
    }
    if ((err = avcodec_open2(enc_, codec, nullptr)) < 0) fail("cannot open the H.264 encoder", err);
    if ((err = avcodec_parameters_from_context(stream_->codecpar, enc_)) < 0) fail("encoder parameters", err);
    stream_->time_base = enc_->time_base;
    // Without the stream's frame rate the muxer ends the track at the last
    // frame's start, and decoders drop that frame (ffprobe counted one fewer).
    stream_->avg_frame_rate = enc_->framerate;
    if ((err = avio_open(&fmt_->pb, path.string().c_str(), AVIO_FLAG_WRITE)) < 0) fail("cannot open for writing", err);
    AVDictionary* mux = nullptr;
    av_dict_set(&mux, "movflags", "+faststart", 0);  // index first: plays while loading
    err = avformat_write_header(fmt_, &mux);
    av_dict_free(&mux);
    if (err < 0) fail("cannot write the MP4 header", err);
    header_written_ = true;
    frame_ = av_frame_alloc();
    packet_ = av_packet_alloc();
    if (!frame_ || !packet_) fail("out of memory", 0);
    frame_->format = enc_->pix_fmt;
    frame_->width = size.width;
    frame_->height = size.height;
    if ((err = av_frame_get_buffer(frame_, 0)) < 0) fail("frame buffer", err);
  } catch (...) {
    release();
    throw;
  }
}

H264Writer::~H264Writer() {
  try {
    close();
  } catch (...) {
    // A destructor must not throw; callers that care call close().
  }
  release();
}

void H264Writer::write(const cv::Mat& bgr) {
  if (closed_) fail("write after close", 0);
  if (bgr.type() != CV_8UC3 || bgr.size() != size_) fail("frame is not CV_8UC3 of the video's size", 0);
  int err = av_frame_make_writable(frame_);
  if (err < 0) fail("frame buffer", err);
  // OpenCV's BGR -> I420 is BT.601 with limited range (white -> Y 235), as
  // tagged above, at 0.25 ms per 1296 x 492 frame where libswscale's accurate
  // rounding took 1.45 ms (measured here).  Its planes are copied row by row
  // into the frame's, whose lines may be padded.
  cv::cvtColor(bgr, i420_, cv::COLOR_BGR2YUV_I420);
  const int w = size_.width, h = size_.height;
  const uint8_t* p = i420_.data;
  for (int plane = 0; plane < 3; ++plane) {
    const int pw = plane ? w / 2 : w, ph = plane ? h / 2 : h;
    for (int y = 0; y < ph; ++y, p += pw) std::memcpy(frame_->data[plane] + y * frame_->linesize[plane], p, pw);
  }
  frame_->pts = pts_++;
  if ((err = avcodec_send_frame(enc_, frame_)) < 0) fail("encoding a frame", err);
  drain(false);
}

void H264Writer::drain(bool flushing) {
  for (;;) {
    const int err = avcodec_receive_packet(enc_, packet_);
    if (err == AVERROR(EAGAIN) || err == AVERROR_EOF) return;
    if (err < 0) fail(flushing ? "flushing the encoder" : "encoding a frame", err);
    av_packet_rescale_ts(packet_, enc_->time_base, stream_->time_base);
    packet_->stream_index = stream_->index;
    const int w = av_interleaved_write_frame(fmt_, packet_);  // takes the packet's data
    if (w < 0) fail("writing a packet", w);
  }
}

void H264Writer::close() {
  if (closed_ || !header_written_) return;
  closed_ = true;
  int err = avcodec_send_frame(enc_, nullptr);
  if (err < 0) fail("flushing the encoder", err);
  drain(true);
  if ((err = av_write_trailer(fmt_)) < 0) fail("writing the MP4 index", err);
  if ((err = avio_closep(&fmt_->pb)) < 0) fail("closing", err);
}

void H264Writer::release() {
  av_packet_free(&packet_);
  av_frame_free(&frame_);
  avcodec_free_context(&enc_);
  if (fmt_) {
    if (fmt_->pb) avio_closep(&fmt_->pb);
    avformat_free_context(fmt_);
    fmt_ = nullptr;
  }
}

}  // namespace reemvs
