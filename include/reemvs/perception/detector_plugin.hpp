#pragma once
// Your own detector in the whole run, from the command line:
//   reemvs run SCENARIO.yaml --detector PLUGIN.so
//   reemvs sweep CAMPAIGN.yaml --detector PLUGIN.so
// It takes ArUco's place wherever ArUco would look at an image: every frame
// with perception.mode aruco, the frames in perception.ideal.aruco_bands with
// ideal perception.  PLUGIN.so is a shared library built against the
// installed package (find_package(reemvs): target reemvs::plugin) that
// defines one C entry point, written by this macro:
//
//   #include <reemvs/perception/detector_plugin.hpp>
//   class MyDetector : public reemvs::Detector {
//    public:
//     explicit MyDetector(const reemvs::DetectorParams& params);
//     reemvs::Observations detect(const cv::Mat& bgr, double stamp) override;
//   };
//   REEMVS_DETECTOR_PLUGIN(MyDetector, "my_detector")
//
// As with a controller plugin, the reemvs executable exports the library
// (ArucoPerception, the marker layout) and refuses a plugin built against
// another reemvs version or plugin ABI, with a message saying which (exit 2).
#include "reemvs/core/version.hpp"
#include "reemvs/perception/detector.hpp"

namespace reemvs {

// Raised whenever Detector, DetectorParams, the observation types or
// DetectorPluginInfo change: a plugin built with another value is refused.
// 2: DetectorParams::set_plate_gate_deg, and ArucoPerception's layout (its
// per-member gates), which a plugin may hold by value.
inline constexpr int kDetectorPluginAbi = 2;

struct DetectorPluginInfo {
  int abi = 0;                      // kDetectorPluginAbi the plugin was built with
  const char* reemvs_version = "";  // kVersion it was built against
  const char* name = "";            // recorded in metrics.json ("detector")
  Detector* (*make)(const DetectorParams& params) = nullptr;  // owned by the caller
};

// The entry point's name: extern "C" const DetectorPluginInfo* reemvs_detector_plugin().
inline constexpr const char* kDetectorPluginSymbol = "reemvs_detector_plugin";

#define REEMVS_DETECTOR_PLUGIN(CLASS, NAME)                                                                          \
  extern "C" const ::reemvs::DetectorPluginInfo* reemvs_detector_plugin() {                                          \
    static const ::reemvs::DetectorPluginInfo info{                                                                 \
        ::reemvs::kDetectorPluginAbi, ::reemvs::kVersion, NAME,                                                     \
        [](const ::reemvs::DetectorParams& params) -> ::reemvs::Detector* { return new CLASS(params); }};          \
    return &info;                                                                                                    \
  }

}  // namespace reemvs
