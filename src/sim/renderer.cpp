#include "reemvs/sim/renderer.hpp"

#define GL_GLEXT_PROTOTYPES
#include <GL/osmesa.h>
#include <GL/glext.h>

#include <chrono>
#include <cstring>
#include <mutex>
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

void OsmesaContext::release() noexcept { OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0); }

void OsmesaContext::makeCurrent() {
  if (!tryMakeCurrent()) throw std::runtime_error("OSMesaMakeCurrent failed");
}

bool OsmesaContext::tryMakeCurrent() noexcept {
  return OSMesaMakeCurrent(static_cast<OSMesaContext>(ctx_), buffer_.data(), GL_UNSIGNED_BYTE, width_, height_);
}

namespace {

// FNV-1a's step over 8-byte words (then the tail's bytes), each mixed down
// (h ^= h >> 32), continued from h: 1.7 MB of textures in a fraction of a
// millisecond, where a byte at a time took 2.4 ms per lease.
std::uint64_t hashBytes(std::uint64_t h, const void* p, size_t n) {
  const auto* b = static_cast<const unsigned char*>(p);
  const auto mix = [&h](std::uint64_t w) {
    h = (h ^ w) * 0x100000001b3ULL;
    h ^= h >> 32;
  };
  size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, b + i, 8);
    mix(w);
  }
  for (; i < n; ++i) mix(b[i]);
  return h;
}
template <class T>
std::uint64_t hashArray(std::uint64_t h, const T* p, long n) {
  h = hashBytes(h, &n, sizeof n);
  return n > 0 && p ? hashBytes(h, p, static_cast<size_t>(n) * sizeof(T)) : h;
}

}  // namespace

std::uint64_t OffscreenRenderer::assetFingerprint(const mjModel& m) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  // What mjr_makeContext copies or uploads, and what mjv_makeScene sizes by.
  h = hashBytes(h, &m.vis.global, sizeof m.vis.global);
  h = hashBytes(h, &m.vis.quality, sizeof m.vis.quality);
  h = hashBytes(h, &m.vis.map, sizeof m.vis.map);
  h = hashBytes(h, &m.vis.scale, sizeof m.vis.scale);
  h = hashBytes(h, &m.vis.rgba, sizeof m.vis.rgba);
  h = hashBytes(h, &m.stat, sizeof m.stat);
  h = hashArray(h, m.tex_type, m.ntex);
  h = hashArray(h, m.tex_width, m.ntex);
  h = hashArray(h, m.tex_height, m.ntex);
  h = hashArray(h, m.tex_rgb, m.ntexdata);
  h = hashArray(h, m.mesh_vertadr, m.nmesh);
  h = hashArray(h, m.mesh_vertnum, m.nmesh);
  h = hashArray(h, m.mesh_texcoordadr, m.nmesh);
  h = hashArray(h, m.mesh_faceadr, m.nmesh);
  h = hashArray(h, m.mesh_facenum, m.nmesh);
  h = hashArray(h, m.mesh_graphadr, m.nmesh);
  h = hashArray(h, m.mesh_vert, 3L * m.nmeshvert);
  h = hashArray(h, m.mesh_normal, 3L * m.nmeshvert);
  h = hashArray(h, m.mesh_texcoord, 2L * m.nmeshtexvert);
  h = hashArray(h, m.mesh_face, 3L * m.nmeshface);
  h = hashArray(h, m.mesh_graph, m.nmeshgraph);
  h = hashArray(h, m.hfield_size, 4L * m.nhfield);
  h = hashArray(h, m.hfield_nrow, m.nhfield);
  h = hashArray(h, m.hfield_ncol, m.nhfield);
  h = hashArray(h, m.hfield_adr, m.nhfield);
  h = hashArray(h, m.hfield_data, m.nhfielddata);
  h = hashArray(h, m.skin_vertadr, m.nskin);
  h = hashArray(h, m.skin_vertnum, m.nskin);
  h = hashArray(h, m.skin_texcoordadr, m.nskin);
  h = hashArray(h, m.skin_faceadr, m.nskin);
  h = hashArray(h, m.skin_facenum, m.nskin);
  h = hashArray(h, m.skin_face, 3L * m.nskinface);
  h = hashArray(h, m.skin_texcoord, 2L * m.nskintexvert);
  // mjr_makeContext builds a display list per plane geom from its size and,
  // for an infinite plane, its material's texture repeat.
  for (int g = 0; g < m.ngeom; ++g) {
    if (m.geom_type[g] != mjGEOM_PLANE) continue;
    h = hashBytes(h, &g, sizeof g);
    h = hashBytes(h, m.geom_size + 3 * g, 3 * sizeof(mjtNum));
    const int mat = m.geom_matid[g];
    h = hashBytes(h, &mat, sizeof mat);
    if (mat >= 0) h = hashBytes(h, m.mat_texrepeat + 2 * mat, 2 * sizeof(float));
  }
  return h;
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
  const bool current = gl_->tryMakeCurrent();  // what follows frees this context's objects
  if (part_fbo_ != 0 && current) {
    const GLuint ids[2] = {part_colour_, part_depth_};
    glDeleteRenderbuffers(2, ids);
    glDeleteFramebuffers(1, &part_fbo_);
  }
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

void OffscreenRenderer::checkDestination(const cv::Mat& dst) const {
  checkSize(dst.cols, dst.rows);
  if (dst.type() != CV_8UC3) throw std::invalid_argument("render: destination must be CV_8UC3");
}

void OffscreenRenderer::updateScene(const mjModel& m, mjData& d, int cam_id, const RenderFlags& flags) {
  if (cam_id < 0 || cam_id >= m.ncam) throw std::invalid_argument("render: bad camera id");
  gl_->makeCurrent();
  camera_.type = mjCAMERA_FIXED;
  camera_.fixedcamid = cam_id;
  for (int g = 0; g < mjNGROUP; ++g) option_.sitegroup[g] = flags.show_sites ? 1 : 0;
  mjv_updateScene(&m, &d, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
  scene_.flags[mjRND_SHADOW] = flags.shadows;
  scene_.flags[mjRND_REFLECTION] = flags.reflections;
  scene_.flags[mjRND_SKYBOX] = flags.skybox;
}

void OffscreenRenderer::toBgr(const unsigned char* rgba, cv::Mat& dst) {
  // OpenGL rows are bottom-up: each row is converted (RGBA to BGR) straight
  // into its flipped place in dst, one pass (0.12 ms against 0.31 ms for a
  // flip and then a conversion, measured at 656 x 492).
  const cv::Mat src(dst.rows, dst.cols, CV_8UC4, const_cast<unsigned char*>(rgba));
  for (int y = 0; y < dst.rows; ++y) {
    cv::Mat row = dst.row(y);
    cv::cvtColor(src.row(dst.rows - 1 - y), row, cv::COLOR_RGBA2BGR);
  }
}

void OffscreenRenderer::renderInto(const mjModel& m, mjData& d, int cam_id, cv::Mat& dst, const RenderFlags& flags) {
  const int width = dst.cols, height = dst.rows;
  checkDestination(dst);
  const auto t0 = std::chrono::steady_clock::now();
  updateScene(m, d, cam_id, flags);
  const mjrRect viewport{0, 0, width, height};
  mjr_render(viewport, &scene_, &context_);
  const auto t1 = std::chrono::steady_clock::now();
  readColour(width, height);
  toBgr(rgba_.data(), dst);
  const auto t2 = std::chrono::steady_clock::now();
  last_draw_s_ = std::chrono::duration<double>(t1 - t0).count();
  last_readback_s_ = std::chrono::duration<double>(t2 - t1).count();
}

void OffscreenRenderer::bindPartBuffer(int width, int height) {
  if (part_fbo_ == 0) {
    // The formats of MuJoCo's off-screen buffer, so that depth tests round alike.
    GLint colour = 0, depth = 0, format_colour = GL_RGBA8, format_depth = GL_DEPTH24_STENCIL8;
    glBindFramebuffer(GL_FRAMEBUFFER, context_.offFBO);
    glGetFramebufferAttachmentParameteriv(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_FRAMEBUFFER_ATTACHMENT_OBJECT_NAME, &colour);
    glGetFramebufferAttachmentParameteriv(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_FRAMEBUFFER_ATTACHMENT_OBJECT_NAME, &depth);
    glBindRenderbuffer(GL_RENDERBUFFER, static_cast<GLuint>(colour));
    glGetRenderbufferParameteriv(GL_RENDERBUFFER, GL_RENDERBUFFER_INTERNAL_FORMAT, &format_colour);
    glBindRenderbuffer(GL_RENDERBUFFER, static_cast<GLuint>(depth));
    glGetRenderbufferParameteriv(GL_RENDERBUFFER, GL_RENDERBUFFER_INTERNAL_FORMAT, &format_depth);
    part_format_colour_ = format_colour;
    part_format_depth_ = format_depth;
    GLuint ids[2];
    glGenFramebuffers(1, &part_fbo_);
    glGenRenderbuffers(2, ids);
    part_colour_ = ids[0];
    part_depth_ = ids[1];
  }
  glBindFramebuffer(GL_FRAMEBUFFER, part_fbo_);
  if (width != part_w_ || height != part_h_) {
    glBindRenderbuffer(GL_RENDERBUFFER, part_colour_);
    glRenderbufferStorage(GL_RENDERBUFFER, static_cast<GLenum>(part_format_colour_), width, height);
    glBindRenderbuffer(GL_RENDERBUFFER, part_depth_);
    glRenderbufferStorage(GL_RENDERBUFFER, static_cast<GLenum>(part_format_depth_), width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, part_colour_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, part_depth_);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      mjr_setBuffer(mjFB_OFFSCREEN, &context_);
      throw std::runtime_error("render: the partial framebuffer is incomplete");
    }
    part_w_ = width;
    part_h_ = height;
  }
}

void OffscreenRenderer::renderRegionInto(const mjModel& m, mjData& d, int cam_id, cv::Mat& dst, const cv::Rect& region,
                                         const RenderFlags& flags) {
  const int width = dst.cols, height = dst.rows;
  checkDestination(dst);
  if (region.area() <= 0 || (region & cv::Rect(0, 0, width, height)) != region)
    throw std::invalid_argument("render: the region must be a non-empty part of the image");
  if (!rendersParts(flags)) {
    renderInto(m, d, cam_id, dst, flags);
    return;
  }
  const auto t0 = std::chrono::steady_clock::now();
  updateScene(m, d, cam_id, flags);
  // OpenGL's rows count from the bottom: the region's far corner, in its terms,
  // is (x + w, height - y); llvmpipe bins in 64 px tiles from the origin.
  constexpr int kTile = 64;
  const auto upToTile = [](int v, int cap) { return std::min(cap, (v + kTile - 1) / kTile * kTile); };
  bindPartBuffer(upToTile(region.x + region.width, width), upToTile(height - region.y, height));
  const mjrRect viewport{0, 0, width, height};
  mjr_render(viewport, &scene_, &context_);
  const auto t1 = std::chrono::steady_clock::now();
  readPixels(part_fbo_, region.x, height - region.y - region.height, region.width, region.height);
  cv::Mat part = dst(region);
  toBgr(rgba_.data(), part);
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
  readPixels(source, 0, 0, width, height);
}

void OffscreenRenderer::readPixels(unsigned fbo, int x, int y, int width, int height) {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(x, y, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba_.data());
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);  // MuJoCo's own binding, as it left it
}

}  // namespace reemvs

namespace reemvs {

void OffscreenRenderer::bindToThisThread() { gl_->makeCurrent(); }
void OffscreenRenderer::unbindFromThisThread() { OsmesaContext::release(); }

namespace {

// Renderers a process keeps: at most one per renderer a run holds at once
// (the head camera's, the pipelined camera's, the video's two).
constexpr size_t kKeptRenderers = 4;

struct RendererPool {
  std::mutex mutex;
  bool reuse = false;
  std::vector<std::pair<std::uint64_t, std::unique_ptr<OffscreenRenderer>>> kept;  // by asset fingerprint
  RendererLeaseCounts counts;
};
RendererPool& pool() {
  static RendererPool p;
  return p;
}

}  // namespace

void ReturnRenderer::operator()(OffscreenRenderer* r) const {
  std::unique_ptr<OffscreenRenderer> owned(r);
  RendererPool& p = pool();
  std::lock_guard<std::mutex> lock(p.mutex);
  if (!p.reuse || !fingerprint) return;  // destroyed here, on its thread
  if (p.kept.size() >= kKeptRenderers) p.kept.erase(p.kept.begin());  // the least recently kept goes (it binds itself to go)
  owned->unbindFromThisThread();
  p.kept.emplace_back(*fingerprint, std::move(owned));
}

RendererLease leaseRenderer(const mjModel& m) {
  RendererPool& p = pool();
  bool reuse = false;
  {
    std::lock_guard<std::mutex> lock(p.mutex);
    reuse = p.reuse;
    if (!reuse) ++p.counts.made;
  }
  if (!reuse) return RendererLease(new OffscreenRenderer(m), ReturnRenderer{});  // no fingerprint: never kept
  const std::uint64_t f = OffscreenRenderer::assetFingerprint(m);
  std::unique_ptr<OffscreenRenderer> found;
  {
    std::lock_guard<std::mutex> lock(p.mutex);
    for (auto it = p.kept.begin(); it != p.kept.end(); ++it)
      if (it->first == f) {
        found = std::move(it->second);
        p.kept.erase(it);
        ++p.counts.reused;
        break;
      }
    if (!found) ++p.counts.made;
  }
  if (found) {
    found->bindToThisThread();
    return RendererLease(found.release(), ReturnRenderer{f});
  }
  return RendererLease(new OffscreenRenderer(m), ReturnRenderer{f});
}

void setRendererReuse(bool on) {
  RendererPool& p = pool();
  std::vector<std::pair<std::uint64_t, std::unique_ptr<OffscreenRenderer>>> drop;
  {
    std::lock_guard<std::mutex> lock(p.mutex);
    p.reuse = on;
    if (!on) drop.swap(p.kept);
  }
  drop.clear();  // each freed with its own context current (the destructor binds it)
}

RendererLeaseCounts rendererLeaseCounts() {
  std::lock_guard<std::mutex> lock(pool().mutex);
  return pool().counts;
}

}  // namespace reemvs
