#pragma once
// The geometry of marker views (incidence, slant, border margin) and the
// conversion of image points to and from OpenCV's; the observations
// themselves are core/observations.hpp.
#include <array>
#include <opencv2/core.hpp>

#include "reemvs/core/enum_names.hpp"
#include "reemvs/core/observations.hpp"
#include "reemvs/core/pose.hpp"

namespace reemvs {

// Angle (deg) between a marker's normal (z of cMx) and the line of sight to
// its centre: 0 face-on, 90 edge-on.
double incidenceDeg(const Pose& cMx);

// A view's angle as a missed band measures it (ideal_perception.hpp): the
// incidence, or the line of sight's angle from the normal within the
// marker's x-z plane (along_x: atan2(|v_x|, v_z), v the direction to the
// camera in the marker's frame) or its y-z plane (along_y), the slant that
// foreshortens the marker along that one axis.
enum class ViewAngle { Incidence, AlongX, AlongY };
inline constexpr EnumName<ViewAngle> kViewAngleNames[] = {
    {ViewAngle::Incidence, "incidence"}, {ViewAngle::AlongX, "along_x"}, {ViewAngle::AlongY, "along_y"}};
constexpr const auto& enumNames(ViewAngle) { return kViewAngleNames; }
double viewAngleDeg(const Pose& cMx, ViewAngle a);

// Smallest distance (px) of the corners to the image border; negative if outside.
double borderMargin(const std::array<ImagePoint, 4>& corners, int width, int height);

inline cv::Point2f toCv(const ImagePoint& p) { return {p.x, p.y}; }
inline ImagePoint fromCv(const cv::Point2f& p) { return {p.x, p.y}; }

}  // namespace reemvs
