// reemvs_make_markers: write the ArUco marker textures of the scene
// (models/markers/aruco_<id>.png) from OpenCV's dictionary.
//   reemvs_make_markers [OUTPUT_DIR]   (default: <source>/models/markers)
// tests/perception/marker_layout_test.cpp checks the committed files against
// what this tool makes.
#include <filesystem>
#include <iostream>
#include <vector>
#include <opencv2/imgcodecs.hpp>

#include "reemvs/core/source_dir.hpp"
#include "reemvs/core/version.hpp"
#include "reemvs/perception/marker_layout.hpp"

int main(int argc, char** argv) {
  const std::filesystem::path dir =
      argc > 1 ? std::filesystem::path(argv[1]) : std::filesystem::path(reemvs::kSourceDir) / "models" / "markers";
  std::filesystem::create_directories(dir);
  std::vector<int> ids = {reemvs::kHandMarkerId, reemvs::kObjectMarkerId};
  ids.insert(ids.end(), std::begin(reemvs::kHandSetMarkerIds), std::end(reemvs::kHandSetMarkerIds));
  ids.insert(ids.end(), std::begin(reemvs::kDistractorMarkerIds), std::end(reemvs::kDistractorMarkerIds));
  for (int id : ids) {
    const auto path = dir / reemvs::markerTextureFile(id);
    if (!cv::imwrite(path.string(), reemvs::makeMarkerTexture(id))) {
      std::cerr << "reemvs_make_markers: cannot write " << path << "\n";
      return 1;
    }
    std::cout << path.string() << "\n";
  }
  return 0;
}
