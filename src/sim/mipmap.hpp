#pragma once
// Mipmap levels of an RGB texture made on the CPU exactly as Mesa's llvmpipe
// makes them in glGenerateMipmap (a linear blit from each level to the next),
// for the renderer's own texture upload (sim/renderer.hpp): the same texels
// without the tenth of a second llvmpipe's first mipmap generation in a
// context spends compiling its blit.
//
// The blit samples level l at the centre of each texel of level l + 1
// (max(1, size / 2) along each axis) bilinearly: rows first, then columns,
// each lerp (a (256 - w) + b w + 128) >> 8 with the weight w in 256ths,
// rounded.  Where the weights are exact this is llvmpipe's result bit for bit
// (tests/sim/mipmap_test.cpp compares every level with glGenerateMipmap's):
// from an even size every weight is one half, whatever the float rounding of
// the texel centres; from a size of 1 there is one texel; from an odd size
// onto a power of two up to 128, the centres are exact binary fractions and
// the weights whole 256ths.  Elsewhere llvmpipe's own float interpolation
// decides a weight near a half-256th (279 onto 139 differed in one row of 89
// values over 455 levels of random textures), and exactMipmapChain is false.
#include <vector>

namespace reemvs {

// Whether every reduction of a w x h texture's chain, down to 1 x 1, has exact weights (above).
bool exactMipmapChain(int w, int h);

// The level after an RGB level of w x h texels (rows packed, 3 bytes per
// texel); its size in nw x nh.
std::vector<unsigned char> nextMipmapLevel(const unsigned char* rgb, int w, int h, int& nw, int& nh);

}  // namespace reemvs
