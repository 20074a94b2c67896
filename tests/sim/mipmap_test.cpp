// The renderer's own mipmaps (src/sim/mipmap.hpp) against Mesa's llvmpipe
// glGenerateMipmap: every level of every texture whose chain has exact
// weights equal bit for bit, the shipped markers' included.
#define GL_GLEXT_PROTOTYPES
#include <GL/osmesa.h>
#include <GL/glext.h>
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "reemvs/core/source_dir.hpp"
#include "reemvs/sim/mujoco.hpp"
#include "reemvs/sim/renderer.hpp"
#include "sim/mipmap.hpp"

using namespace reemvs;

namespace {

// Levels of rgb (w x h) that glGenerateMipmap and nextMipmapLevel disagree on.
int levelsThatDiffer(const unsigned char* rgb, int w, int h, int& levels) {
  GLuint id = 0;
  glGenTextures(1, &id);
  glBindTexture(GL_TEXTURE_2D, id);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB, w, h, 0, GL_RGB, GL_UNSIGNED_BYTE, rgb);
  glGenerateMipmap(GL_TEXTURE_2D);
  std::vector<unsigned char> cpu(rgb, rgb + static_cast<size_t>(w) * h * 3);
  int differ = 0;
  levels = 0;
  for (int l = 1; w > 1 || h > 1; ++l) {
    int nw, nh;
    cpu = nextMipmapLevel(cpu.data(), w, h, nw, nh);
    std::vector<unsigned char> gl(cpu.size());
    glGetTexImage(GL_TEXTURE_2D, l, GL_RGB, GL_UNSIGNED_BYTE, gl.data());
    differ += gl != cpu ? 1 : 0;
    ++levels;
    w = nw;
    h = nh;
  }
  glDeleteTextures(1, &id);
  return differ;
}

}  // namespace

TEST(Mipmap, EqualsLlvmpipesGenerateMipmapWhereverTheChainIsExact) {
  OsmesaContext gl(64, 64);
  std::mt19937 rng(7);
  const std::vector<std::pair<int, int>> sizes = {{288, 288}, {9, 9}, {17, 5}, {256, 64}, {1, 9},
                                                  {3, 1},     {130, 66}, {64, 64}, {288, 144}, {33, 257}};
  int compared = 0;
  for (const auto& [w, h] : sizes) {
    ASSERT_TRUE(exactMipmapChain(w, h)) << w << "x" << h;
    std::vector<unsigned char> rgb(static_cast<size_t>(w) * h * 3);
    for (auto& v : rgb) v = static_cast<unsigned char>(rng() & 255);
    int levels = 0;
    EXPECT_EQ(levelsThatDiffer(rgb.data(), w, h, levels), 0) << w << "x" << h;
    compared += levels;
  }
  EXPECT_GT(compared, 50);
  // The shipped markers, as the model holds them.
  const ModelPtr m = loadModel(std::string(kSourceDir) + "/models/scene_pregrasp.xml");
  ASSERT_GT(m->ntex, 0);
  EXPECT_TRUE(OffscreenRenderer::uploadsOwnTextures(*m));
  for (int t = 0; t < m->ntex; ++t) {
    int levels = 0;
    EXPECT_EQ(levelsThatDiffer(m->tex_rgb + m->tex_adr[t], m->tex_width[t], m->tex_height[t], levels), 0)
        << "texture " << t;
    EXPECT_EQ(levels, 8);  // 144 .. 1
  }
}

// Sizes whose chain has a reduction from an odd size onto a size that is not
// a power of two up to 128 are left to glGenerateMipmap.
TEST(Mipmap, ChainsWithInexactWeightsAreRefused) {
  EXPECT_FALSE(exactMipmapChain(279, 279));  // 279 onto 139
  EXPECT_FALSE(exactMipmapChain(100, 60));   // 25 onto 12
  EXPECT_FALSE(exactMipmapChain(300, 200));  // 75 onto 37
  EXPECT_FALSE(exactMipmapChain(513, 2));    // 513 onto 256
  EXPECT_FALSE(exactMipmapChain(0, 4));
  EXPECT_TRUE(exactMipmapChain(1, 1));
}
