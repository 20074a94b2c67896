#pragma once
// Where reemvs finds its data: models/, scenarios/ (with campaigns/) and the
// plotting scripts tools/plot_run.py and tools/plot_campaign.py.  In order:
//   1. $REEMVS_DATA_DIR, when set (to run against another tree);
//   2. <directory of the running executable>/../share/reemvs: an installed
//      reemvs, whatever its prefix (cmake --install, the .deb);
//   3. <directory of the running executable>/reemvs-data or ../reemvs-data:
//      the build tree, where CMake links reemvs-data to the source tree;
//   4. the configured install prefix's share/reemvs (a program of yours that
//      links the installed library).
// The first that holds models/ wins; the installed binary never looks at the
// source tree.
#include <filesystem>

namespace reemvs {

std::filesystem::path dataDir();

}  // namespace reemvs
