// Marker tracking (perception/marker_tracker.hpp): fresh, held for the hold
// time, then lost; fresh again when seen.
#include <gtest/gtest.h>

#include "reemvs/perception/marker_tracker.hpp"

using namespace reemvs;

namespace {
constexpr double kHold = 1.0;  // s, the 2013 hold time (scenario default)

MarkerObservation seen(double stamp, double x) {
  MarkerObservation ob;
  ob.id = 582;
  ob.detected = true;
  ob.status = MarkerStatus::Fresh;
  ob.stamp = stamp;
  ob.cMx = ObservedPose::fromGroundTruth(makePose(Mat3::Identity(), Vec3(x, 0, 0.6)));
  return ob;
}
MarkerObservation unseen(double stamp) {
  MarkerObservation ob;
  ob.id = 582;
  ob.stamp = stamp;
  return ob;
}
}  // namespace

TEST(MarkerTrack, LostBeforeTheFirstSighting) {
  MarkerTrack track(kHold);
  const MarkerObservation out = track.update(unseen(0.0), 0.0);
  EXPECT_EQ(out.status, MarkerStatus::Lost);
  EXPECT_FALSE(out.detected);
  EXPECT_FALSE(track.everSeen());
}

TEST(MarkerTrack, FreshThenHeldForTheHoldTimeThenLost) {
  MarkerTrack track(kHold);
  EXPECT_EQ(track.update(seen(2.0, 0.1), 2.0).status, MarkerStatus::Fresh);
  // Unseen: the last fresh estimate, held, not detected, with its own stamp.
  const MarkerObservation held = track.update(unseen(2.5), 2.5);
  EXPECT_EQ(held.status, MarkerStatus::Held);
  EXPECT_FALSE(held.detected);
  EXPECT_EQ(held.stamp, 2.0);
  EXPECT_EQ(held.cMx.translation().x(), 0.1);
  EXPECT_EQ(track.update(unseen(3.0), 3.0).status, MarkerStatus::Held);  // exactly the hold time old
  EXPECT_EQ(track.update(unseen(3.04), 3.04).status, MarkerStatus::Lost);
  // Seen again: fresh at once, with the new estimate.
  const MarkerObservation again = track.update(seen(5.0, 0.2), 5.0);
  EXPECT_EQ(again.status, MarkerStatus::Fresh);
  EXPECT_EQ(again.cMx.translation().x(), 0.2);
}

TEST(MarkerTracker, NoImageHoldsBothAndAnImageUpdatesEachMarkerAlone) {
  MarkerTracker tracker(kHold);
  Observations first;
  first.hand = seen(0.0, 0.1);
  first.object = seen(0.0, 0.3);
  Observations out = tracker.update(&first, 0.0);
  EXPECT_EQ(out.hand.status, MarkerStatus::Fresh);
  EXPECT_EQ(out.object.status, MarkerStatus::Fresh);
  // A control cycle with no new image: both held.
  out = tracker.update(nullptr, 0.02);
  EXPECT_EQ(out.hand.status, MarkerStatus::Held);
  EXPECT_EQ(out.object.status, MarkerStatus::Held);
  // An image that shows the hand only: the hand fresh, the object still held, then lost.
  Observations hand_only;
  hand_only.hand = seen(0.5, 0.15);
  hand_only.object = unseen(0.5);
  out = tracker.update(&hand_only, 0.5);
  EXPECT_EQ(out.hand.status, MarkerStatus::Fresh);
  EXPECT_EQ(out.object.status, MarkerStatus::Held);
  EXPECT_EQ(out.object.cMx.translation().x(), 0.3);
  hand_only.hand.stamp = hand_only.object.stamp = 1.2;
  out = tracker.update(&hand_only, 1.2);
  EXPECT_EQ(out.object.status, MarkerStatus::Lost);
}
