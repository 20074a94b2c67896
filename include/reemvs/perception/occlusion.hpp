#pragma once
// Occlusion of a marker by scene geometry, for ideal perception: rays from the
// camera centre to nine points of the marker's black square (centre, corners,
// side midpoints, just inside the square), against every primitive geom the
// camera renders (groups 0-2), the marker's own body's included.  Mesh geoms
// are not tested: in this scene they are the floor's checkerboard, which
// cannot stand between the head camera and a marker, and a ray against them
// costs more than all the rest (with them ideal perception ran at 1.7x the
// cost of bare physics stepping, without at about 1.0x: reemvs bench).  A marker with any of them hidden counts as not
// detected: ArUco needs all four corners and the whole border (a hidden
// corner, or a finger across a side, loses it).  Measured against ArUco on the
// same rendered states in tests/perception/ideal_agreement_test.cpp.
#include <mujoco/mujoco.h>

#include <vector>

#include "reemvs/core/pose.hpp"
#include "reemvs/perception/marker_layout.hpp"

namespace reemvs {

class OcclusionTest {
 public:
  // A point is hidden when a geom lies on its ray nearer than this to it:
  // more than the plates' thickness (2 mm) and the texture's offset, so that
  // a ray that grazes the plate's own edge does not count.
  static constexpr double kToleranceM = 0.003;
  // The nine points are on a square this share of the black square's side:
  // ArUco still finds a marker whose corner is clipped by a few pixels (its
  // polygon fit absorbs the cut), so the rays aim just inside the corners.
  static constexpr double kInset = 0.8;

  // A ray whose first geom is the marker's plate reaches the marker.
  OcclusionTest(const mjModel& m, const MarkerSpec& marker);
  // wPc: the camera centre; wMx: the marker frame, both in the world of d
  // (positions current).  True if scene geometry hides part of the marker.
  bool hidden(const mjModel& m, const mjData& d, const Vec3& wPc, const Pose& wMx) const;

 private:
  int plate_geom_;
  double side_;
  std::vector<int> geoms_;  // the geoms that may occlude: rendered primitives
};

}  // namespace reemvs
