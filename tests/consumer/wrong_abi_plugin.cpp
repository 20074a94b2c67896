// A plugin that claims another plugin ABI, of both kinds: reemvs must refuse
// it (exit 2) with a message that says so, never run it.
#include <reemvs/control/controller_plugin.hpp>
#include <reemvs/perception/detector_plugin.hpp>

extern "C" const reemvs::ControllerPluginInfo* reemvs_controller_plugin() {
  static const reemvs::ControllerPluginInfo info{reemvs::kControllerPluginAbi + 1, reemvs::kVersion, "wrong_abi", nullptr};
  return &info;
}

extern "C" const reemvs::DetectorPluginInfo* reemvs_detector_plugin() {
  static const reemvs::DetectorPluginInfo info{reemvs::kDetectorPluginAbi + 1, reemvs::kVersion, "wrong_abi", nullptr};
  return &info;
}
