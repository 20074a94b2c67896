// RenderWorker (run/render_worker.hpp), the thread skeleton of the pipelined
// camera and the video: slots in order, results returned or consumed, a
// failure of a job rethrown to the owner.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "reemvs/core/source_dir.hpp"
#include "reemvs/core/version.hpp"
#include "reemvs/sim/mujoco.hpp"
#include "run/render_worker.hpp"

using namespace reemvs;

namespace {
const ModelPtr& model() {
  static const ModelPtr m = loadModel(std::filesystem::path(kSourceDir) / "models" / "scene_pregrasp.xml");
  return m;
}
}  // namespace

TEST(RenderWorker, ReturnedResultsComeBackInSubmissionOrder) {
  constexpr int kDepth = 3, kItems = 10;
  std::vector<int> input(kDepth), output(kDepth);
  RenderWorker w(*model(), kDepth, RenderWorker::Results::Returned,
                 [&](OffscreenRenderer&, mjData&, int slot) { output[slot] = 2 * input[slot]; });
  int taken = 0;
  for (int i = 0; i < kItems; ++i) {
    if (i >= kDepth) {  // full: take the oldest first
      EXPECT_EQ(output[w.waitOldest()], 2 * taken++);
      w.releaseOldest();
    }
    input[w.acquire()] = i;
    w.submit();
  }
  for (; taken < kItems; ++taken) {
    EXPECT_EQ(output[w.waitOldest()], 2 * taken);
    w.releaseOldest();
  }
  EXPECT_THROW(w.waitOldest(), std::logic_error);
}

TEST(RenderWorker, ConsumedSlotsFreeThemselvesAndFinishRunsEverySubmittedJob) {
  std::atomic<int> ran{0};
  RenderWorker w(*model(), 2, RenderWorker::Results::Consumed, [&](OffscreenRenderer&, mjData&, int) { ++ran; });
  for (int i = 0; i < 7; ++i) {
    w.acquire();  // would wait for ever if consumed slots were not freed
    w.submit();
  }
  w.finish();
  EXPECT_EQ(ran.load(), 7);
  EXPECT_THROW(w.waitOldest(), std::logic_error);  // nothing to take in consumed mode
}

TEST(RenderWorker, AFailingJobIsRethrownToTheOwner) {
  RenderWorker w(*model(), 2, RenderWorker::Results::Returned, [&](OffscreenRenderer&, mjData&, int) {
    throw std::runtime_error("job failed");
  });
  w.acquire();
  w.submit();
  EXPECT_THROW(w.waitOldest(), std::runtime_error);
  EXPECT_THROW(w.acquire(), std::runtime_error);
  EXPECT_THROW(w.finish(), std::runtime_error);
}

TEST(RenderWorker, DepthBelowOneIsRefused) {
  EXPECT_THROW(RenderWorker(*model(), 0, RenderWorker::Results::Returned, [](OffscreenRenderer&, mjData&, int) {}),
               std::invalid_argument);
}
