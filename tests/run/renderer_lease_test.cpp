// Renderers kept for a process's next run (sim/renderer.hpp: leaseRenderer,
// setRendererReuse), as a campaign worker that runs draw after draw keeps
// them: reused only with reuse on and for a model of the same assets, on
// any thread, and rendering the pixels a fresh renderer renders.
#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

#include "reemvs/core/source_dir.hpp"
#include "reemvs/run/outputs.hpp"
#include "reemvs/run/runner.hpp"
#include "reemvs/scenario/scenario.hpp"
#include "reemvs/sim/mujoco.hpp"
#include "reemvs/sim/renderer.hpp"

using namespace reemvs;

namespace {

constexpr int kWidth = 320, kHeight = 240;

ModelPtr scene() { return loadModel(std::filesystem::path(kSourceDir) / "models" / "scene_pregrasp.xml"); }

// The head camera's image of the model at rest.
cv::Mat renderWith(OffscreenRenderer& r, const mjModel& m) {
  DataPtr d = makeData(m);
  mj_forward(&m, d.get());
  return r.render(m, *d, requireId(m, mjOBJ_CAMERA, "head_camera"), kWidth, kHeight).clone();
}

// Resets the pool (reuse off drops what it kept) whatever a test left.
struct ReuseOn {
  ReuseOn() { setRendererReuse(true); }
  ~ReuseOn() { setRendererReuse(false); }
};

}  // namespace

TEST(RendererLease, AKeptRendererIsReusedAndRendersWhatAFreshOneRenders) {
  const ModelPtr m = scene();
  cv::Mat fresh;
  {
    OffscreenRenderer r(*m);
    fresh = renderWith(r, *m);
  }
  const ReuseOn on;
  const RendererLeaseCounts before = rendererLeaseCounts();
  { RendererLease a = leaseRenderer(*m); }  // made, then kept
  cv::Mat again;
  {
    RendererLease b = leaseRenderer(*m);  // the kept one
    again = renderWith(*b, *m);
  }
  const RendererLeaseCounts after = rendererLeaseCounts();
  EXPECT_EQ(after.made - before.made, 1);
  EXPECT_EQ(after.reused - before.reused, 1);
  EXPECT_EQ(cv::norm(fresh, again, cv::NORM_INF), 0.0);
  // Lights and colours are read per frame: a model that differs only in them shares the renderer.
  const ModelPtr lit = scene();
  lit->light_diffuse[0] *= 0.5f;
  lit->geom_rgba[0] *= 0.5f;
  EXPECT_EQ(OffscreenRenderer::assetFingerprint(*lit), OffscreenRenderer::assetFingerprint(*m));
  // Another texture is another renderer.
  const ModelPtr other = scene();
  other->tex_rgb[0] ^= 0xff;
  EXPECT_NE(OffscreenRenderer::assetFingerprint(*other), OffscreenRenderer::assetFingerprint(*m));
  // So is another plane (mjr_makeContext builds each plane's grid once).
  const ModelPtr floor = scene();
  floor->geom_size[3 * requireId(*floor, mjOBJ_GEOM, "floor")] *= 2;
  EXPECT_NE(OffscreenRenderer::assetFingerprint(*floor), OffscreenRenderer::assetFingerprint(*m));
  { RendererLease c = leaseRenderer(*other); }
  EXPECT_EQ(rendererLeaseCounts().made - after.made, 1);
}

TEST(RendererLease, AKeptRendererServesAnotherThread) {
  const ModelPtr m = scene();
  const ReuseOn on;
  cv::Mat here, there;
  {
    RendererLease a = leaseRenderer(*m);
    here = renderWith(*a, *m);
  }
  const int reused = rendererLeaseCounts().reused;
  std::thread t([&] {
    RendererLease b = leaseRenderer(*m);  // made on the main thread, bound here
    there = renderWith(*b, *m);
  });
  t.join();
  EXPECT_EQ(rendererLeaseCounts().reused - reused, 1);
  EXPECT_EQ(cv::norm(here, there, cv::NORM_INF), 0.0);
}

TEST(RendererLease, WithReuseOffALeaseEndsItsRenderer) {
  setRendererReuse(false);
  const ModelPtr m = scene();
  const RendererLeaseCounts before = rendererLeaseCounts();
  { RendererLease a = leaseRenderer(*m); }
  { RendererLease b = leaseRenderer(*m); }
  EXPECT_EQ(rendererLeaseCounts().made - before.made, 2);
  EXPECT_EQ(rendererLeaseCounts().reused, before.reused);
}

// What a campaign worker does: run after run on kept renderers.  Each run's
// trace is the one a fresh process gives (reuse off), ArUco on rendered
// images: in the loop (pregrasp), and with a camera latency, rendered on the
// pipelined camera's own thread with a renderer the loop's thread kept.
TEST(RendererLease, RunsOnKeptRenderersGiveTheTracesOfFreshOnes) {
  const auto scenario = [](const std::vector<std::string>& more) {
    std::vector<std::string> sets = {"stop.duration_s=2"};
    sets.insert(sets.end(), more.begin(), more.end());
    return loadScenario(std::filesystem::path(kSourceDir) / "scenarios" / "pregrasp.yaml", sets);
  };
  const Scenario loop = scenario({}), pipelined = scenario({"camera.latency_s=0.04"});
  setRendererReuse(false);
  const std::string fresh_loop = traceCsv(runScenario(loop), loop);
  const std::string fresh_pipelined = traceCsv(runScenario(pipelined), pipelined);
  const ReuseOn on;
  const int reused = rendererLeaseCounts().reused;
  EXPECT_EQ(traceCsv(runScenario(loop), loop), fresh_loop);            // made, then kept
  EXPECT_EQ(traceCsv(runScenario(loop), loop), fresh_loop);            // on the kept one
  EXPECT_EQ(traceCsv(runScenario(pipelined), pipelined), fresh_pipelined);  // kept by the loop's thread, used on the camera's
  EXPECT_GE(rendererLeaseCounts().reused - reused, 2);
}
