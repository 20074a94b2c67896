#include "reemvs/core/data_dir.hpp"

#include <cstdlib>
#include <system_error>

#include "reemvs/core/version.hpp"

namespace reemvs {

namespace fs = std::filesystem;

fs::path dataDir() {
  const auto holds = [](const fs::path& p) {
    std::error_code ec;
    return fs::is_directory(p / "models", ec);
  };
  if (const char* env = std::getenv("REEMVS_DATA_DIR"); env && *env) return fs::path(env);
  std::error_code ec;
  const fs::path exe = fs::canonical("/proc/self/exe", ec);
  if (!ec) {
    const fs::path dir = exe.parent_path();
    for (const fs::path& p : {dir / ".." / "share" / "reemvs", dir / "reemvs-data", dir / ".." / "reemvs-data"})
      if (holds(p)) return p.lexically_normal();
  }
  return fs::path(kConfiguredDataDir);
}

}  // namespace reemvs
