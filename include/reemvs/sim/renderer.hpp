#pragma once
// Off-screen rendering of any MJCF camera to a BGR cv::Mat, with no display:
// an OSMesa software context, MuJoCo's mjvScene and mjrContext, all RAII.
// Buffers are allocated once; render() allocates nothing per frame.
#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <opencv2/core.hpp>
#include <vector>
#include "reemvs/sim/render_flags.hpp"

namespace reemvs {

// An OSMesa context with its colour buffer, current on the creating thread.
class OsmesaContext {
 public:
  OsmesaContext(int width, int height);
  ~OsmesaContext();
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;
  void makeCurrent();
  bool tryMakeCurrent() noexcept;  // false where OSMesa refuses
  static void release() noexcept;  // no context current on the calling thread

 private:
  void* ctx_ = nullptr;  // OSMesaContext
  std::vector<unsigned char> buffer_;
  int width_, height_;
};

class OffscreenRenderer {
 public:
  // What a renderer holds of its model (the assets MuJoCo uploads: textures,
  // meshes, height fields, skins; the off-screen buffer's size and the
  // visual settings its context copies), as one number: a renderer made for
  // one model renders any other of the same fingerprint alike (geoms,
  // materials, lights and the headlight are read from the model per frame).
  static std::uint64_t assetFingerprint(const mjModel& m);
  // Makes this renderer's context current on the calling thread / releases
  // it from the calling thread (a renderer reused by another thread).
  void bindToThisThread();
  void unbindFromThisThread();

  // The model must declare <visual><global offwidth offheight> at least as large
  // as any image rendered; max_geoms bounds the scene.
  // lean: lean passes (setLeanPasses) and, where every texture's mipmaps can
  // be made exactly on the CPU (uploadsOwnTextures), the textures uploaded by
  // this renderer rather than by mjr_makeContext; false: MuJoCo's own upload
  // and passes, for comparison.
  explicit OffscreenRenderer(const mjModel& m, int max_geoms = 2000, bool lean = true);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // Render camera `cam_id` at width x height; returns a BGR image, rows top-down,
  // valid until the next call.  Throws std::invalid_argument if the size
  // exceeds the model's off-screen buffer.
  const cv::Mat& render(const mjModel& m, mjData& d, int cam_id, int width, int height,
                        const RenderFlags& flags = {});
  // The same into `dst` (CV_8UC3 of the size to render; may be a view into a
  // larger image, as a pane of a video frame), without an intermediate copy.
  void renderInto(const mjModel& m, mjData& d, int cam_id, cv::Mat& dst, const RenderFlags& flags = {});

  // The same image as renderInto inside `region` of dst (CV_8UC3, the whole
  // frame's size), for less: OpenGL rasterises a framebuffer from its origin,
  // so the scene is drawn, with the whole frame's projection and viewport,
  // into a framebuffer that ends at region's far corner (rounded up to
  // llvmpipe's 64 px tiles), and only region is read back.  The pixels in
  // region equal a whole render's (tested: a smaller viewport or a shifted
  // one would round vertices differently and move edge pixels); dst's others
  // are left as they were.  Renders the whole frame where a part cannot be
  // (shadows, whose pass binds MuJoCo's own framebuffer; multisampling).
  // region must lie inside dst.
  void renderRegionInto(const mjModel& m, mjData& d, int cam_id, cv::Mat& dst, const cv::Rect& region,
                        const RenderFlags& flags = {});
  // Whether renderRegionInto renders a part with these flags (else the whole frame).
  bool rendersParts(const RenderFlags& flags) const { return !flags.shadows && context_.offSamples == 0; }

  // Lean passes (on by default): with no shadows, reflections or
  // multisampling, a render is drawn by mjr_render as ever, but (1) into a
  // framebuffer of this renderer's whose depth buffer has no stencil (MuJoCo
  // clears depth and colour but not stencil, and llvmpipe clears a packed
  // depth-stencil buffer's depth alone pixel by pixel), (2) without the
  // geoms that cannot cover a pixel of the image or region rendered (their
  // bounding sphere wholly outside a side of its frustum, or behind the
  // camera), and (3) with the opaque geoms nearest first, so that llvmpipe's
  // depth test discards the hidden pixels of farther ones before shading
  // them, except where two may tie in the depth test (their boxes meet), or
  // either is transparent or has no box, which keep MuJoCo's order.  The
  // pixels are the same (24 depth bits either way, depth-tested alike; a
  // geom culled covered no pixel rendered; opaque surfaces do not blend):
  // tested against MuJoCo's own pass, which off gives, on several scenes and
  // poses.  A scene with an opaque reflective plane or box keeps every geom
  // in MuJoCo's order (mjr_render draws the first such geom first, blended).
  void setLeanPasses(bool on) { lean_ = on; }
  bool leanPasses() const { return lean_; }
  // Whether this renderer uploaded the model's textures itself (see the constructor).
  bool ownTextures() const { return own_textures_; }
  // Whether a lean renderer uploads m's textures itself: every one 2D, with
  // a mipmap chain whose every reduction has exact bilinear weights (even
  // sizes, or an odd one onto a power of two up to 128: the shipped 288 px
  // markers' 288 .. 18, 9, 4, 2, 1), so that the levels made on the CPU are
  // llvmpipe's own bit for bit (tested against glGenerateMipmap's).
  static bool uploadsOwnTextures(const mjModel& m);

  // The last render split in its two stages (for benchmarks), seconds.
  double lastDrawSeconds() const { return last_draw_s_; }
  // The geoms the last render drew (a lean pass leaves out those that cover no pixel rendered).
  int lastGeomsDrawn() const { return scene_.ngeom; }
  double lastReadbackSeconds() const { return last_readback_s_; }

 private:
  void checkSize(int width, int height) const;
  void checkDestination(const cv::Mat& dst) const;  // CV_8UC3, of a size the buffer holds
  void readColour(int width, int height);  // the off-screen colour buffer into rgba_
  // The rectangle (OpenGL's coordinates, rows from the bottom) of framebuffer fbo's colour into rgba_.
  void readPixels(unsigned fbo, int x, int y, int width, int height);
  // The scene as mjv_updateScene makes it for camera cam_id with these flags.
  void updateScene(const mjModel& m, mjData& d, int cam_id, const RenderFlags& flags);
  // rgba_ (rows bottom-up, `rows` of them, dst.cols wide) into dst, flipped and converted.
  static void toBgr(const unsigned char* rgba, cv::Mat& dst);
  // A framebuffer of this renderer's (renderRegionInto's part, a lean
  // pass's whole frame): made at its first use with the colour format of
  // MuJoCo's off-screen buffer and its depth format (24 bits and stencil) or,
  // without stencil, GL_DEPTH_COMPONENT24; resized to width x height.
  struct Framebuffer {
    unsigned fbo = 0, colour = 0, depth = 0;
    int width = 0, height = 0;
    bool asked_stencil = false;  // what the last bindBuffer asked for (given stencil anyway where the depth-only format is not 24 bits)
  };
  void bindBuffer(Framebuffer& b, int width, int height, bool stencil);
  void freeBuffer(Framebuffer& b);
  Framebuffer part_, whole_;
  int format_colour_ = 0, format_depth_stencil_ = 0;  // MuJoCo's off-screen buffer's
  bool leanPass(const RenderFlags& flags) const { return lean_ && rendersParts(flags) && !flags.reflections; }
  // A lean pass's scene: the geoms that can cover a pixel of `view` (of a
  // width x height image), the opaque ones nearest first (see setLeanPasses).
  void cullAndOrder(const cv::Rect& view, int width, int height);
  // The scene's geoms reordered nearest first, except that two that may tie
  // in the depth test keep MuJoCo's order (see the body).
  void nearestFirst(const mjvGLCamera& cam);
  // Scenes with more geoms than this keep MuJoCo's order: the ordering tests
  // every pair (n^2 box tests and a byte each: 64 k at 256, against 35
  // geoms in the shipped scene).
  static constexpr int kMaxGeomsOrdered = 256;
  // m: two geoms whose boxes are farther apart than this (plus
  // kTieDepthQuanta depth quanta) cannot tie in the depth test: 1 cm, above
  // a quantum (5 um at 1 m with the scene's 12 mm near plane) by far.
  static constexpr float kTieMarginM = 0.01f;
  // Depth quanta added to that margin: the depth interpolation's rounding, with room to spare.
  static constexpr float kTieDepthQuanta = 64.0f;
  // px: a geom is left out only when its bounding sphere lies this far
  // outside the view (the float rounding of the frustum's sides).
  static constexpr float kCullMarginPx = 1.0f;
  // mjr_render's test for an opaque geom (rgba alpha at least this).
  static constexpr float kOpaqueAlpha = 0.995f;
  struct GeomBox {
    bool boxed = false;       // worldBox gave c and h (cullAndOrder)
    bool known = false;       // boxed and opaque: ordered by its box (nearestFirst)
    float c[3], h[3], reach;  // centre, half extents; reach: the far corner's distance from the camera
  };
  // cullAndOrder's and nearestFirst's buffers, kept from frame to frame (no
  // allocation per frame); boxes_ holds each kept geom's box, computed once.
  std::vector<GeomBox> boxes_;
  std::vector<char> ties_, drawn_;
  std::vector<int> blockers_, order_;
  // A scene geom's box in the world (centre, half extents); false for a type not bounded here.
  bool worldBox(const mjvGeom& g, float centre[3], float half[3]) const;
  std::vector<std::array<float, 6>> mesh_boxes_;  // per mesh: centre, half extents in its frame
  std::vector<mjvGeom> ordered_;                  // nearestFirst's copy of the scene's geoms
  bool lean_ = true;
  bool own_textures_ = false;
  void uploadTextures(const mjModel& m);  // every texture of m, with its mipmaps, into context_
  std::unique_ptr<OsmesaContext> gl_;
  mjvScene scene_;
  mjrContext context_;
  mjvOption option_;
  mjvCamera camera_;
  std::vector<unsigned char> rgba_;  // as read, rows bottom-up
  cv::Mat bgr_;
  int max_w_, max_h_;
  double last_draw_s_ = 0, last_readback_s_ = 0;
};

// The renderers of a process, kept for its next run when reuse is on (a
// campaign worker that runs draw after draw: making a renderer, an OSMesa
// context with the model's assets uploaded, is most of a run's setup).  Off
// by default: a lease's end then destroys its renderer, as before.
struct ReturnRenderer {
  // The model's asset fingerprint, for a renderer leased with reuse on (the
  // one it is kept under); none: destroyed at the lease's end.
  std::optional<std::uint64_t> fingerprint;
  void operator()(OffscreenRenderer* r) const;
};
using RendererLease = std::unique_ptr<OffscreenRenderer, ReturnRenderer>;
// A kept renderer of m's fingerprint, bound to the calling thread, else a new one.
RendererLease leaseRenderer(const mjModel& m);
void setRendererReuse(bool on);
// Renderers made and reused by leaseRenderer in this process (for tests and benchmarks).
struct RendererLeaseCounts {
  int made = 0, reused = 0;
};
RendererLeaseCounts rendererLeaseCounts();

}  // namespace reemvs
