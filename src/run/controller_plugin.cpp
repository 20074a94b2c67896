#include "reemvs/run/controller_plugin.hpp"

#include <dlfcn.h>

#include <cstring>

#include "reemvs/core/errors.hpp"

namespace reemvs {

LoadedController loadControllerPlugin(const std::filesystem::path& so) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path path = fs::absolute(so, ec).lexically_normal();
  const auto fail = [&path](const std::string& what) { return InputError("--controller", "", 0, path.string() + ": " + what); };
  if (!fs::is_regular_file(path, ec)) throw fail("no such plugin file (a shared library, PLUGIN.so)");
  // RTLD_LOCAL: two plugins' symbols never meet; never closed: the
  // controllers it makes run its code until the process ends.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw fail(std::string("cannot load it: ") + dlerror());
  using Entry = const ControllerPluginInfo* (*)();
  void* sym = dlsym(handle, kControllerPluginSymbol);
  if (!sym) throw fail(std::string("no entry point ") + kControllerPluginSymbol + " (write REEMVS_CONTROLLER_PLUGIN(YourClass, \"name\"))");
  Entry entry;
  static_assert(sizeof entry == sizeof sym);
  std::memcpy(&entry, &sym, sizeof entry);
  const ControllerPluginInfo* info = entry();
  if (!info) throw fail("its entry point returned nothing");
  if (info->abi != kControllerPluginAbi)
    throw fail("built for controller plugin ABI " + std::to_string(info->abi) + ", this reemvs has ABI " +
               std::to_string(kControllerPluginAbi) + ": rebuild it against this reemvs");
  if (!info->reemvs_version || std::strcmp(info->reemvs_version, kVersion) != 0)
    throw fail(std::string("built against reemvs ") + (info->reemvs_version ? info->reemvs_version : "?") +
               ", this is reemvs " + kVersion + ": rebuild it against this reemvs");
  if (!info->make) throw fail("its entry point gives no factory");
  LoadedController c;
  c.name = info->name && *info->name ? info->name : path.stem().string();
  c.path = path;
  const auto make = info->make;
  c.factory = [make](ModelPtr nominal, const ControlParams& params) {
    return std::unique_ptr<Controller>(make(nominal, params));
  };
  return c;
}

}  // namespace reemvs
