#include "reemvs/sim/renderer.hpp"

#include "mipmap.hpp"

#define GL_GLEXT_PROTOTYPES
#include <GL/osmesa.h>
#include <GL/glext.h>

#include <algorithm>
#include <chrono>
#include <cmath>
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

bool OffscreenRenderer::uploadsOwnTextures(const mjModel& m) {
  if (m.ntex > static_cast<int>(sizeof(mjrContext::texture) / sizeof(mjrContext::texture[0]))) return false;
  for (int t = 0; t < m.ntex; ++t)
    if (m.tex_type[t] != mjTEXTURE_2D || !exactMipmapChain(m.tex_width[t], m.tex_height[t])) return false;
  return true;
}

void OffscreenRenderer::uploadTextures(const mjModel& m) {
  GLint alignment = 4, unit = GL_TEXTURE0;
  glGetIntegerv(GL_UNPACK_ALIGNMENT, &alignment);
  glGetIntegerv(GL_ACTIVE_TEXTURE, &unit);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glActiveTexture(GL_TEXTURE0);
  for (int t = 0; t < m.ntex; ++t) {
    GLuint id = 0;
    glGenTextures(1, &id);
    glBindTexture(GL_TEXTURE_2D, id);
    int w = m.tex_width[t], h = m.tex_height[t];
    const unsigned char* data = m.tex_rgb + m.tex_adr[t];
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB, w, h, 0, GL_RGB, GL_UNSIGNED_BYTE, data);
    std::vector<unsigned char> level;
    for (int l = 1; w > 1 || h > 1; ++l) {
      int nw, nh;
      level = nextMipmapLevel(l == 1 ? data : level.data(), w, h, nw, nh);
      glTexImage2D(GL_TEXTURE_2D, l, GL_RGB, nw, nh, 0, GL_RGB, GL_UNSIGNED_BYTE, level.data());
      w = nw;
      h = nh;
    }
    // MuJoCo's parameters for a 2D texture (read back from its own upload).
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    context_.texture[t] = id;
    context_.textureType[t] = mjTEXTURE_2D;
  }
  context_.ntexture = m.ntex;
  // As MuJoCo leaves texture unit 0 after making a 2D texture: its
  // coordinates generated in object space (the planes are set per geom as it draws).
  if (m.ntex > 0) {
    glTexGeni(GL_S, GL_TEXTURE_GEN_MODE, GL_OBJECT_LINEAR);
    glTexGeni(GL_T, GL_TEXTURE_GEN_MODE, GL_OBJECT_LINEAR);
  }
  glActiveTexture(static_cast<GLenum>(unit));
  glPixelStorei(GL_UNPACK_ALIGNMENT, alignment);
}

OffscreenRenderer::OffscreenRenderer(const mjModel& m, int max_geoms, bool lean)
    : max_w_(m.vis.global.offwidth), max_h_(m.vis.global.offheight) {
  lean_ = lean;
  gl_ = std::make_unique<OsmesaContext>(max_w_, max_h_);
  mjv_defaultScene(&scene_);
  mjr_defaultContext(&context_);
  mjv_defaultOption(&option_);
  mjv_defaultCamera(&camera_);
  mjv_makeScene(&m, &scene_, max_geoms);
  // Lean: MuJoCo's context without its textures (a shallow copy of the
  // model that has none), and the textures uploaded here with their
  // mipmaps made on the CPU: the levels llvmpipe would make (uploadsOwnTextures),
  // without the ~0.1 s its first glGenerateMipmap in a context spends compiling.
  // The CPU's levels are llvmpipe's: another rasteriser's are left to it.
  const char* gl_renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  own_textures_ = lean && m.ntex > 0 && uploadsOwnTextures(m) && gl_renderer && std::strstr(gl_renderer, "llvmpipe");
  if (own_textures_) {
    mjModel bare = m;
    bare.ntex = 0;
    bare.ntexdata = 0;
    mjr_makeContext(&bare, &context_, mjFONTSCALE_100);
    uploadTextures(m);
  } else {
    mjr_makeContext(&m, &context_, mjFONTSCALE_100);
  }
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN) throw std::runtime_error("MuJoCo off-screen buffer unavailable");
  // Each mesh's box in its frame (centre, half extents), for nearestFirst.
  mesh_boxes_.resize(static_cast<size_t>(m.nmesh));
  for (int k = 0; k < m.nmesh; ++k) {
    float lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    const float* v = m.mesh_vert + 3L * m.mesh_vertadr[k];
    for (int i = 0; i < m.mesh_vertnum[k]; ++i)
      for (int a = 0; a < 3; ++a) {
        lo[a] = i == 0 ? v[3 * i + a] : std::min(lo[a], v[3 * i + a]);
        hi[a] = i == 0 ? v[3 * i + a] : std::max(hi[a], v[3 * i + a]);
      }
    for (int a = 0; a < 3; ++a) {
      mesh_boxes_[k][a] = 0.5f * (lo[a] + hi[a]);
      mesh_boxes_[k][3 + a] = 0.5f * (hi[a] - lo[a]);
    }
  }
  rgba_.resize(static_cast<size_t>(max_w_) * max_h_ * 4);
}

OffscreenRenderer::~OffscreenRenderer() {
  const bool current = gl_->tryMakeCurrent();  // what follows frees this context's objects
  if (current) {
    freeBuffer(part_);
    freeBuffer(whole_);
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
  const bool lean = leanPass(flags);
  if (lean) {
    cullAndOrder(cv::Rect(0, 0, width, height), width, height);
    bindBuffer(whole_, width, height, false);
  }
  mjr_render(viewport, &scene_, &context_);
  const auto t1 = std::chrono::steady_clock::now();
  if (lean)
    readPixels(whole_.fbo, 0, 0, width, height);
  else
    readColour(width, height);
  toBgr(rgba_.data(), dst);
  const auto t2 = std::chrono::steady_clock::now();
  last_draw_s_ = std::chrono::duration<double>(t1 - t0).count();
  last_readback_s_ = std::chrono::duration<double>(t2 - t1).count();
}

void OffscreenRenderer::cullAndOrder(const cv::Rect& view, int width, int height) {
  // mjr_render draws the first opaque reflective plane or box of the scene
  // (reflectance > 0) before the others, blended, reflections on or off:
  // leaving geoms out or moving them would change which one that is.
  for (int i = 0; i < scene_.ngeom; ++i) {
    const mjvGeom& g = scene_.geoms[i];
    if ((g.type == mjGEOM_PLANE || g.type == mjGEOM_BOX) && g.rgba[3] >= kOpaqueAlpha && g.reflectance > 0) return;
  }
  const mjvGLCamera cam = mjv_averageCamera(scene_.camera, scene_.camera + 1);
  const float* f = cam.forward;
  const float* u = cam.up;
  const float r[3] = {f[1] * u[2] - f[2] * u[1], f[2] * u[0] - f[0] * u[2], f[0] * u[1] - f[1] * u[0]};
  // The view's sides on the near plane (mjr_render's frustum: its width from
  // the viewport's aspect), kCullMarginPx out (float rounding), as the
  // slopes x/z and y/z in the camera's frame (x right, y up, z forward).
  const float n = cam.frustum_near, half_w = 0.5f * (cam.frustum_top - cam.frustum_bottom) * width / height;
  const float left = cam.frustum_center - half_w, px_x = 2 * half_w / width;
  const float px_y = (cam.frustum_top - cam.frustum_bottom) / height;
  const float m = kCullMarginPx;
  const float x0 = (left + px_x * (view.x - m)) / n, x1 = (left + px_x * (view.x + view.width + m)) / n;
  const float y1 = (cam.frustum_top - px_y * (view.y - m)) / n;
  const float y0 = (cam.frustum_top - px_y * (view.y + view.height + m)) / n;
  // A sphere (centre at x, y, z; radius b) wholly outside the half-space
  // where a / z >= s (a: x or y), or where a / z <= s.
  const auto below = [](float a, float z, float s, float b) { return (s * z - a) > b * std::sqrt(1 + s * s); };
  const auto above = [](float a, float z, float s, float b) { return (a - s * z) > b * std::sqrt(1 + s * s); };
  int kept = 0;
  boxes_.resize(static_cast<size_t>(scene_.ngeom));
  for (int i = 0; i < scene_.ngeom; ++i) {
    mjvGeom& g = scene_.geoms[i];
    // The geom's bounding sphere: about its box's centre where it has a box
    // (kept for nearestFirst), else MuJoCo's radius about its frame (0 for
    // decor: never culled).
    GeomBox box;
    box.boxed = g.objtype == mjOBJ_GEOM && worldBox(g, box.c, box.h);
    const float* c = box.boxed ? box.c : g.pos;
    const float b = box.boxed ? std::sqrt(box.h[0] * box.h[0] + box.h[1] * box.h[1] + box.h[2] * box.h[2]) : g.modelrbound;
    const float ex = c[0] - cam.pos[0], ey = c[1] - cam.pos[1], ez = c[2] - cam.pos[2];
    g.camdist = std::sqrt(ex * ex + ey * ey + ez * ez);  // nearestFirst's key
    if (b > 0) {
      const float x = ex * r[0] + ey * r[1] + ez * r[2], y = ex * u[0] + ey * u[1] + ez * u[2];
      const float z = ex * f[0] + ey * f[1] + ez * f[2];
      if (z < -b || below(x, z, x0, b) || above(x, z, x1, b) || below(y, z, y0, b) || above(y, z, y1, b)) continue;
    }
    if (kept != i) scene_.geoms[kept] = g;
    boxes_[static_cast<size_t>(kept)] = box;
    ++kept;
  }
  scene_.ngeom = kept;
  nearestFirst(cam);
}

bool OffscreenRenderer::worldBox(const mjvGeom& g, float centre[3], float half[3]) const {
  float e[3] = {0, 0, 0}, c[3] = {0, 0, 0};  // in the geom's frame: half extents about c
  const float* s = g.size;
  switch (g.type) {
    case mjGEOM_BOX:
    case mjGEOM_SPHERE:
    case mjGEOM_ELLIPSOID:
    case mjGEOM_CYLINDER:
      std::copy(s, s + 3, e);
      break;
    case mjGEOM_CAPSULE:
      e[0] = s[0];
      e[1] = s[1];
      e[2] = s[2] + std::max(s[0], s[1]);
      break;
    case mjGEOM_MESH: {
      // mjv_updateScene's mesh data id is twice the mesh's (plus one for its
      // convex hull, whose box is the mesh's).
      const int mesh = g.dataid / 2;
      if (g.dataid < 0 || mesh >= static_cast<int>(mesh_boxes_.size())) return false;
      std::copy(mesh_boxes_[mesh].begin(), mesh_boxes_[mesh].begin() + 3, c);
      std::copy(mesh_boxes_[mesh].begin() + 3, mesh_boxes_[mesh].end(), e);
      break;
    }
    default:  // planes, height fields, lines, arrows, skins: not bounded here
      return false;
  }
  const float* R = g.mat;  // row-major: world = pos + R local
  for (int i = 0; i < 3; ++i) {
    centre[i] = g.pos[i] + R[3 * i] * c[0] + R[3 * i + 1] * c[1] + R[3 * i + 2] * c[2];
    half[i] = std::abs(R[3 * i]) * e[0] + std::abs(R[3 * i + 1]) * e[1] + std::abs(R[3 * i + 2]) * e[2];
  }
  return true;
}

void OffscreenRenderer::nearestFirst(const mjvGLCamera& cam) {
  const int n = scene_.ngeom;
  if (n > kMaxGeomsOrdered) return;
  const size_t un = static_cast<size_t>(n);
  // Two geoms may tie in the depth test only where their surfaces come
  // within a few depth quanta of each other along a ray (they touch, or
  // interpenetrate, as a robot's links do at their joints): there the one
  // drawn last wins, so such a pair keeps MuJoCo's order.  A pair whose
  // boxes, each grown by kTieMarginM plus kTieDepthQuanta depth quanta at its
  // far side (z^2 / (near 2^24) per quantum, 24 depth bits), do not meet
  // cannot tie.  A geom without a box, or transparent (MuJoCo sorts those
  // itself, and an unstable sort depends on their order), ties with all.
  // boxes_: cullAndOrder's, one per geom kept.
  for (size_t i = 0; i < un; ++i) {
    GeomBox& b = boxes_[i];
    b.known = b.boxed && scene_.geoms[i].rgba[3] >= kOpaqueAlpha;
    if (!b.known) continue;
    float d2 = 0;
    for (int k = 0; k < 3; ++k) {
      const float far = std::abs(b.c[k] - cam.pos[k]) + b.h[k];
      d2 += far * far;
    }
    b.reach = std::sqrt(d2);
  }
  const float near = std::max(cam.frustum_near, 1e-6f);
  const auto mayTie = [&](const GeomBox& a, const GeomBox& b) {
    if (!a.known || !b.known) return true;
    const float z = std::max(a.reach, b.reach);
    const float margin = kTieMarginM + kTieDepthQuanta * z * z / (near * 16777216.0f);
    for (int k = 0; k < 3; ++k)
      if (std::abs(a.c[k] - b.c[k]) > a.h[k] + b.h[k] + margin) return false;
    return true;
  };
  // Greedy, O(n^2): the nearest geom not drawn yet none of whose earlier
  // geoms it may tie with is waiting (blockers_ counts those still waiting).
  ties_.assign(un * un, 0);
  blockers_.assign(un, 0);
  for (size_t i = 0; i < un; ++i)
    for (size_t j = 0; j < i; ++j)
      if (mayTie(boxes_[i], boxes_[j])) {
        ties_[j * un + i] = 1;
        ++blockers_[i];
      }
  drawn_.assign(un, 0);
  order_.clear();
  for (size_t step = 0; step < un; ++step) {
    size_t pick = un;
    for (size_t i = 0; i < un; ++i)
      if (!drawn_[i] && blockers_[i] == 0 && (pick == un || scene_.geoms[i].camdist < scene_.geoms[pick].camdist)) pick = i;
    // The first geom not drawn has no earlier one waiting: a pick always exists.
    drawn_[pick] = 1;
    order_.push_back(static_cast<int>(pick));
    for (size_t i = pick + 1; i < un; ++i)
      if (ties_[pick * un + i]) --blockers_[i];
  }
  ordered_.assign(scene_.geoms, scene_.geoms + n);
  for (size_t i = 0; i < un; ++i) scene_.geoms[i] = ordered_[static_cast<size_t>(order_[i])];
}

void OffscreenRenderer::freeBuffer(Framebuffer& b) {
  if (b.fbo == 0) return;
  const GLuint ids[2] = {b.colour, b.depth};
  glDeleteRenderbuffers(2, ids);
  glDeleteFramebuffers(1, &b.fbo);
  b = Framebuffer{};
}

void OffscreenRenderer::bindBuffer(Framebuffer& b, int width, int height, bool stencil) {
  const bool asked_stencil = stencil;
  if (format_colour_ == 0) {
    // The formats of MuJoCo's off-screen buffer, so that colours and depth tests round alike.
    GLint colour = 0, depth = 0, format_colour = GL_RGBA8, format_depth = GL_DEPTH24_STENCIL8;
    glBindFramebuffer(GL_FRAMEBUFFER, context_.offFBO);
    glGetFramebufferAttachmentParameteriv(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_FRAMEBUFFER_ATTACHMENT_OBJECT_NAME, &colour);
    glGetFramebufferAttachmentParameteriv(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_FRAMEBUFFER_ATTACHMENT_OBJECT_NAME, &depth);
    glBindRenderbuffer(GL_RENDERBUFFER, static_cast<GLuint>(colour));
    glGetRenderbufferParameteriv(GL_RENDERBUFFER, GL_RENDERBUFFER_INTERNAL_FORMAT, &format_colour);
    glBindRenderbuffer(GL_RENDERBUFFER, static_cast<GLuint>(depth));
    glGetRenderbufferParameteriv(GL_RENDERBUFFER, GL_RENDERBUFFER_INTERNAL_FORMAT, &format_depth);
    format_colour_ = format_colour;
    format_depth_stencil_ = format_depth;
  }
  if (b.fbo == 0) {
    GLuint ids[2];
    glGenFramebuffers(1, &b.fbo);
    glGenRenderbuffers(2, ids);
    b.colour = ids[0];
    b.depth = ids[1];
  }
  glBindFramebuffer(GL_FRAMEBUFFER, b.fbo);
  if (width == b.width && height == b.height && asked_stencil == b.asked_stencil) return;
  glBindRenderbuffer(GL_RENDERBUFFER, b.colour);
  glRenderbufferStorage(GL_RENDERBUFFER, static_cast<GLenum>(format_colour_), width, height);
  glBindRenderbuffer(GL_RENDERBUFFER, b.depth);
  glRenderbufferStorage(GL_RENDERBUFFER, stencil ? static_cast<GLenum>(format_depth_stencil_) : GL_DEPTH_COMPONENT24,
                        width, height);
  if (!stencil) {
    // The depth test rounds as MuJoCo's only with its 24 bits: another
    // driver's depth-only format falls back to MuJoCo's depth-stencil one.
    GLint bits = 0;
    glGetRenderbufferParameteriv(GL_RENDERBUFFER, GL_RENDERBUFFER_DEPTH_SIZE, &bits);
    if (bits != 24) {
      stencil = true;
      glRenderbufferStorage(GL_RENDERBUFFER, static_cast<GLenum>(format_depth_stencil_), width, height);
    }
  }
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, b.colour);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_STENCIL_ATTACHMENT, GL_RENDERBUFFER, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, stencil ? GL_DEPTH_STENCIL_ATTACHMENT : GL_DEPTH_ATTACHMENT,
                            GL_RENDERBUFFER, b.depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    mjr_setBuffer(mjFB_OFFSCREEN, &context_);
    b.width = b.height = 0;
    throw std::runtime_error("render: a framebuffer of the renderer's is incomplete");
  }
  b.asked_stencil = asked_stencil;
  b.width = width;
  b.height = height;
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
  const bool lean = leanPass(flags);
  if (lean) cullAndOrder(region, width, height);
  bindBuffer(part_, upToTile(region.x + region.width, width), upToTile(height - region.y, height), !lean);
  const mjrRect viewport{0, 0, width, height};
  mjr_render(viewport, &scene_, &context_);
  const auto t1 = std::chrono::steady_clock::now();
  readPixels(part_.fbo, region.x, height - region.y - region.height, region.width, region.height);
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
  owned->setLeanPasses(true);  // as a fresh one: a lease never hands on a caller's switch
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
