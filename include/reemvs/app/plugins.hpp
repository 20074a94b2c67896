#pragma once
// Loading a controller or a detector of the user's from a shared library
// (control/controller_plugin.hpp, perception/detector_plugin.hpp): what
// `--controller PLUGIN.so` and `--detector PLUGIN.so` do.
#include <filesystem>
#include <string>

#include "reemvs/control/controller.hpp"
#include "reemvs/perception/detector.hpp"

namespace reemvs {

struct LoadedController {
  std::string name;              // the plugin's name
  std::filesystem::path path;    // absolute
  ControllerFactory factory;     // for RunOptions::controller
};

struct LoadedDetector {
  std::string name;
  std::filesystem::path path;
  DetectorFactory factory;       // for RunOptions::detector
};

// Loads PLUGIN.so (kept loaded for the life of the process) and checks its
// entry point, ABI and version.  Throws InputError naming the option
// (--controller, --detector) and the file: no such file, not a loadable
// library (dlopen's message), no entry point, another ABI or version.
LoadedController loadControllerPlugin(const std::filesystem::path& so);
LoadedDetector loadDetectorPlugin(const std::filesystem::path& so);

}  // namespace reemvs
