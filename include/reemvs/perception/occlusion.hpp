#pragma once
// Occlusion of a marker by scene geometry, for ideal perception: rays from the
// camera centre to 25 points of the marker's black square (its centre, its
// corners just inside, and the middle of each other module of its black
// border), against every primitive geom the camera renders (groups 0-2), the
// marker's own body's included.  ArUco needs the whole border: its contour is
// the black square's, and a finger or an edge across the border joins it to
// what lies outside.  On the states of the robustness campaign's ideal runs
// (seed 16, rendered again), the border points hide the hand plate in 129
// states more than the nine points tested before (centre, corners and side
// midpoints at 0.8 of the half-side); ArUco missed the plate in every one of
// them, and found it in none of the states they hide.  Mesh geoms are not
// tested: in this scene they
// are the floor's checkerboard, which cannot stand between the head camera
// and a marker, and a ray against them costs more than all the rest (with
// them ideal perception ran at 1.7x the cost of bare physics stepping,
// without at about 1.0x: reemvs bench).  Measured against ArUco on the same
// rendered states in tests/perception/ideal_agreement_test.cpp.
#include <mujoco/mujoco.h>

#include <vector>

#include "reemvs/core/pose.hpp"
#include "reemvs/perception/marker_layout.hpp"

namespace reemvs {

class OcclusionTest {
 public:
  // A point is hidden when a geom of the marker's own body lies on its ray
  // nearer than this to it: more than the plates' thickness (2 mm) and the
  // texture's offset, so that a ray that grazes the plate's own edge or the
  // face it is mounted on does not count ...
  static constexpr double kToleranceM = 0.003;
  // ... and any other geom nearer than this: a surface a millimetre in front
  // of the plate hides it from the camera as well as one a metre in front
  // (the hand's plate pushed just under the can's lid: robustness campaign,
  // draw 15, where ArUco lost the hand and ideal perception, with the
  // body's tolerance for every geom, still saw it).
  static constexpr double kOtherBodyToleranceM = 1e-4;
  // The corner points are on a square this share of the black square's side:
  // ArUco still finds a marker whose corner is clipped by a few pixels (its
  // polygon fit absorbs the cut), so the rays aim just inside the corners.
  static constexpr double kCornerInset = 0.8;

  // A ray whose first geom is the marker's plate reaches the marker.
  OcclusionTest(const mjModel& m, const MarkerSpec& marker);
  // wPc: the camera centre; wMx: the marker frame, both in the world of d
  // (positions current).  True if scene geometry hides part of the marker.
  bool hidden(const mjModel& m, const mjData& d, const Vec3& wPc, const Pose& wMx) const;
  // The same test: the first geom found in front of the marker, -1 when none is.
  int occluder(const mjModel& m, const mjData& d, const Vec3& wPc, const Pose& wMx) const;

  // The ray test itself, for any geoms and points: the first of `geoms`
  // that lies between wPc and one of `points` (in the plane of the marker
  // frame wMx), with the tolerances above (kToleranceM for a geom of
  // own_body, the marker's own; -1 for none), or -1.  The view planner
  // (control/view_plan.cpp) runs it on the robot's own geoms.
  static int firstOccluder(const mjModel& m, const mjData& d, const std::vector<int>& geoms, int own_body,
                           const Vec3& wPc, const Pose& wMx, const std::vector<Vec2>& points);

 private:
  int plate_geom_;
  double side_;
  std::vector<int> geoms_;    // the geoms that may occlude: rendered primitives
  std::vector<Vec2> points_;  // where the rays aim, in the marker's plane (m)
};

}  // namespace reemvs
