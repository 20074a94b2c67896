// A plugin that claims another plugin ABI: reemvs must refuse it (exit 2)
// with a message that says so, never run it.
#include <reemvs/run/controller_plugin.hpp>

extern "C" const reemvs::ControllerPluginInfo* reemvs_controller_plugin() {
  static const reemvs::ControllerPluginInfo info{reemvs::kControllerPluginAbi + 1, reemvs::kVersion, "wrong_abi", nullptr};
  return &info;
}
