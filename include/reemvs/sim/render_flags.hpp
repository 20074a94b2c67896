#pragma once
// What the off-screen renderer draws besides the scene (sim/renderer.hpp):
// the scenario's camera.render keys.

namespace reemvs {

struct RenderFlags {
  bool shadows = false;      // triples the cost with Mesa's software rasteriser
  bool reflections = false;
  bool skybox = false;
  bool show_sites = false;
};

}  // namespace reemvs
