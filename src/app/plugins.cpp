#include "reemvs/app/plugins.hpp"

#include <dlfcn.h>

#include <cstring>

#include "reemvs/control/controller_plugin.hpp"
#include "reemvs/core/errors.hpp"
#include "reemvs/perception/detector_plugin.hpp"

namespace reemvs {

namespace {

// What differs between the two kinds of plugin.
struct PluginKind {
  const char* option;  // --controller
  const char* symbol;  // its entry point
  const char* macro;   // what writes the entry point
  const char* what;    // "controller"
  int abi;             // this reemvs's
};

// The checked entry point's answer of the plugin `so`, and its absolute path.
template <class Info>
std::pair<const Info*, std::filesystem::path> loadEntry(const std::filesystem::path& so, const PluginKind& kind) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path path = fs::absolute(so, ec).lexically_normal();
  const auto fail = [&](const std::string& what) { return InputError(kind.option, "", 0, path.string() + ": " + what); };
  if (!fs::is_regular_file(path, ec)) throw fail("no such plugin file (a shared library, PLUGIN.so)");
  // RTLD_LOCAL: two plugins' symbols never meet; never closed: what it makes
  // runs its code until the process ends.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw fail(std::string("cannot load it: ") + dlerror());
  void* sym = dlsym(handle, kind.symbol);
  if (!sym) throw fail(std::string("no entry point ") + kind.symbol + " (write " + kind.macro + "(YourClass, \"name\"))");
  using Entry = const Info* (*)();
  Entry entry;
  static_assert(sizeof entry == sizeof sym);
  std::memcpy(&entry, &sym, sizeof entry);
  const Info* info = entry();
  if (!info) throw fail("its entry point returned nothing");
  if (info->abi != kind.abi)
    throw fail("built for " + std::string(kind.what) + " plugin ABI " + std::to_string(info->abi) + ", this reemvs has ABI " +
               std::to_string(kind.abi) + ": rebuild it against this reemvs");
  if (!info->reemvs_version || std::strcmp(info->reemvs_version, kVersion) != 0)
    throw fail(std::string("built against reemvs ") + (info->reemvs_version ? info->reemvs_version : "?") +
               ", this is reemvs " + kVersion + ": rebuild it against this reemvs");
  if (!info->make) throw fail("its entry point gives no factory");
  return {info, path};
}

std::string pluginName(const char* name, const std::filesystem::path& path) {
  return name && *name ? name : path.stem().string();
}

}  // namespace

LoadedController loadControllerPlugin(const std::filesystem::path& so) {
  const auto [info, path] = loadEntry<ControllerPluginInfo>(
      so, {"--controller", kControllerPluginSymbol, "REEMVS_CONTROLLER_PLUGIN", "controller", kControllerPluginAbi});
  const auto make = info->make;
  return {pluginName(info->name, path), path, [make](ModelPtr nominal, const ControlParams& params) {
            return std::unique_ptr<Controller>(make(nominal, params));
          }};
}

LoadedDetector loadDetectorPlugin(const std::filesystem::path& so) {
  const auto [info, path] = loadEntry<DetectorPluginInfo>(
      so, {"--detector", kDetectorPluginSymbol, "REEMVS_DETECTOR_PLUGIN", "detector", kDetectorPluginAbi});
  const auto make = info->make;
  return {pluginName(info->name, path), path,
          [make](const DetectorParams& params) { return std::unique_ptr<Detector>(make(params)); }};
}

}  // namespace reemvs
