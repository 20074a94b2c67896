#include "reemvs/sim/renderer.hpp"

#define GL_GLEXT_PROTOTYPES
#include <GL/osmesa.h>
#include <GL/glext.h>

#include <chrono>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

namespace reemvs {

OsmesaContext::OsmesaContext(int width, int height)
    : buffer_(static_cast<size_t>(width) * height * 4), width_(width), height_(height) {
  OSMesaContext c = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
  if (!c) throw std::runtime_error("OSMesaCreateContextExt failed");
  ctx_ = c;
  makeCurrent();
}

OsmesaContext::~OsmesaContext() {
  if (ctx_) OSMesaDestroyContext(static_cast<OSMesaContext>(ctx_));
}

void OsmesaContext::makeCurrent() {
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(ctx_), buffer_.data(), GL_UNSIGNED_BYTE, width_, height_))
    throw std::runtime_error("OSMesaMakeCurrent failed");
}

OffscreenRenderer::OffscreenRenderer(const mjModel& m, int max_geoms)
    : max_w_(m.vis.global.offwidth), max_h_(m.vis.global.offheight) {
  gl_ = std::make_unique<OsmesaContext>(max_w_, max_h_);
  mjv_defaultScene(&scene_);
  mjr_defaultContext(&context_);
  mjv_defaultOption(&option_);
  mjv_defaultCamera(&camera_);
  mjv_makeScene(&m, &scene_, max_geoms);
  mjr_makeContext(&m, &context_, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN) throw std::runtime_error("MuJoCo off-screen buffer unavailable");
  rgba_.resize(static_cast<size_t>(max_w_) * max_h_ * 4);
}

OffscreenRenderer::~OffscreenRenderer() {
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
}

const cv::Mat& OffscreenRenderer::render(const mjModel& m, mjData& d, int cam_id, int width, int height,
                                         const RenderFlags& flags) {
  checkSize(width, height);
  bgr_.create(height, width, CV_8UC3);
  renderInto(m, d, cam_id, bgr_, flags);
  return bgr_;
}

void OffscreenRenderer::checkSize(int width, int height) const {
  if (width <= 0 || height <= 0 || width > max_w_ || height > max_h_)
    throw std::invalid_argument("render " + std::to_string(width) + "x" + std::to_string(height) +
                                " exceeds the model's offwidth x offheight " + std::to_string(max_w_) + "x" +
                                std::to_string(max_h_));
}

void OffscreenRenderer::renderInto(const mjModel& m, mjData& d, int cam_id, cv::Mat& dst, const RenderFlags& flags) {
  const int width = dst.cols, height = dst.rows;
  checkSize(width, height);
  if (dst.type() != CV_8UC3) throw std::invalid_argument("render: destination must be CV_8UC3");
  if (cam_id < 0 || cam_id >= m.ncam) throw std::invalid_argument("render: bad camera id");
  gl_->makeCurrent();
  const auto t0 = std::chrono::steady_clock::now();
  camera_.type = mjCAMERA_FIXED;
  camera_.fixedcamid = cam_id;
  for (int g = 0; g < mjNGROUP; ++g) option_.sitegroup[g] = flags.show_sites ? 1 : 0;
  mjv_updateScene(&m, &d, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
  scene_.flags[mjRND_SHADOW] = flags.shadows;
  scene_.flags[mjRND_REFLECTION] = flags.reflections;
  scene_.flags[mjRND_SKYBOX] = flags.skybox;
  const mjrRect viewport{0, 0, width, height};
  mjr_render(viewport, &scene_, &context_);
  const auto t1 = std::chrono::steady_clock::now();
  readColour(width, height);
  // OpenGL rows are bottom-up: each row is converted (RGBA to BGR) straight
  // into its flipped place in dst, one pass (0.12 ms against 0.31 ms for a
  // flip and then a conversion, measured at 656 x 492).
  const cv::Mat rgba(height, width, CV_8UC4, rgba_.data());
  for (int y = 0; y < height; ++y) {
    cv::Mat row = dst.row(y);
    cv::cvtColor(rgba.row(height - 1 - y), row, cv::COLOR_RGBA2BGR);
  }
  const auto t2 = std::chrono::steady_clock::now();
  last_draw_s_ = std::chrono::duration<double>(t1 - t0).count();
  last_readback_s_ = std::chrono::duration<double>(t2 - t1).count();
}

void OffscreenRenderer::readColour(int width, int height) {
  // As mjr_readPixels does, but in RGBA: Mesa copies its RGBA colour buffer
  // as it is (0.06 ms per 656 x 492 frame) where RGB costs a conversion
  // (0.27 ms, measured on llvmpipe).  A multisampled buffer is resolved first.
  GLuint source = context_.offFBO;
  if (context_.offSamples > 0) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, context_.offFBO);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, context_.offFBO_r);
    glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    source = context_.offFBO_r;
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, source);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba_.data());
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);  // MuJoCo's own binding, as it left it
}

}  // namespace reemvs
