#pragma once
// Your own controller in the whole run, from the command line:
//   reemvs run SCENARIO.yaml --controller PLUGIN.so
//   reemvs sweep CAMPAIGN.yaml --controller PLUGIN.so
// The run directory, plots, video and campaigns are the same as with the
// built-in controller.  PLUGIN.so is a shared library built against the
// installed package (find_package(reemvs): target reemvs::plugin) that
// defines one C entry point, written by this macro:
//
//   #include <reemvs/control/controller_plugin.hpp>
//   class MyController : public reemvs::Controller {
//    public:
//     MyController(reemvs::ModelPtr nominal, const reemvs::ControlParams& params);
//     reemvs::ControlOutput step(const reemvs::ControlInput& in) override;
//   };
//   REEMVS_CONTROLLER_PLUGIN(MyController, "my_controller")
//
// This header needs only Eigen and reemvs's core and control headers (tested:
// api.plugin_headers).  The plugin does not link the reemvs library: the
// reemvs executable exports it, and the plugin's calls into it
// (KinematicModel, the task laws) resolve there.  A plugin built against
// another reemvs version or plugin ABI is refused with a message saying
// which (exit 2), as is a file that is not one.  Build it with the flags
// that change Eigen's allocation as reemvs was built (-march, the
// sanitizers): vectors cross between the plugin and the executable.
#include "reemvs/control/controller.hpp"
#include "reemvs/core/version.hpp"

namespace reemvs {

// Raised whenever Controller, ControlInput, ControlOutput, TraceColumns,
// ControlParams (with the task and robust parameter structs it holds), the
// observation types or ControllerPluginInfo change: a plugin built with
// another value is refused.  Between releases the version check (kVersion)
// refuses any other build.
inline constexpr int kControllerPluginAbi = 6;  // 6: ControlParams::hand_face_gates_rad, RobustParams::view_plan_reconfigure and acquisition_clear; 5: ControlOutput::seeking_view; 4: RobustParams::view_plan, ControlParams' marker sides; 3: ControlParams::hand_faces, RobustParams' harder-world switches

// What a plugin's entry point returns.
struct ControllerPluginInfo {
  int abi = 0;                         // kControllerPluginAbi the plugin was built with
  const char* reemvs_version = "";     // kVersion it was built against
  const char* name = "";               // recorded in metrics.json ("controller")
  Controller* (*make)(const ModelPtr& nominal, const ControlParams& params) = nullptr;  // owned by the caller
};

// The entry point's name: extern "C" const ControllerPluginInfo* reemvs_controller_plugin().
inline constexpr const char* kControllerPluginSymbol = "reemvs_controller_plugin";

#define REEMVS_CONTROLLER_PLUGIN(CLASS, NAME)                                                             \
  extern "C" const ::reemvs::ControllerPluginInfo* reemvs_controller_plugin() {                           \
    static const ::reemvs::ControllerPluginInfo info{                                                    \
        ::reemvs::kControllerPluginAbi, ::reemvs::kVersion, NAME,                                        \
        [](const ::reemvs::ModelPtr& nominal, const ::reemvs::ControlParams& params) -> ::reemvs::Controller* { \
          return new CLASS(nominal, params);                                                             \
        }};                                                                                               \
    return &info;                                                                                         \
  }

}  // namespace reemvs
