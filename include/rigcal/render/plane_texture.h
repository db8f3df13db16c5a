// Texture of a scene plane (scene.h `planes:`: walls, floor, posters): a
// random quadtree "Mondrian" of constant-albedo squares, made for visual
// odometry front ends (KLT, FAST/ORB) and rendered exactly like a board.
//
// The rectangle [0, w] x [0, h] of the plane's z = 0 is cut into square cells
// of edge `cell_size` (the last column/row is clipped at w/h). Cells group
// into aligned blocks of 2^l x 2^l cells, l = 0..levels-1, whose lower-left
// corners lie at multiples of 2^l * cell_size. Starting from the top-level
// blocks (2^(levels-1) cells), each block of level l > 0 splits into its four
// children with probability `split_probability`; a block that does not split
// (or a single cell) is a leaf and gets one albedo. The decisions and albedos
// are hashes (MixSeed) of (seed, level, block x, block y): the texture is
// deterministic, independent of the plane size, and not periodic.
// Leaf albedos are u' = 0.5 + 0.5 sign(2u-1) |2u-1|^0.6 mapped to
// [0.04, 0.96] (u uniform): pushed towards black and white, so most leaf
// edges are high-contrast. The result has corners, T- and X-junctions and
// isolated squares (blobs) at every scale from cell_size to
// 2^(levels-1) * cell_size and no flat area larger than a top-level block.
//
// The texture is a BoardTexture (a rectilinear grid of constant cells), so
// the renderer integrates it exactly over each pixel's footprint (coverage.h):
// no aliasing, no supersampling. Planes are textured on both sides: seen from
// behind (camera at plane z < 0) the same texture appears mirrored.
#pragma once

#include <cstdint>

#include "rigcal/render/board_texture.h"

namespace rigcal {

struct PlaneTextureOptions {
  uint64_t seed = 1;
  double cell_size = 0.02;         // edge of the finest squares, metres, in [1e-4, 10]
  int levels = 4;                  // block sizes 1..2^(levels-1) cells, 1..10
  double split_probability = 0.6;  // in [0, 1]
  // Throws InputError (field = the scene key under `texture`, e.g. "cell_size").
  void Check() const;
};

// Largest number of cells of one plane texture (a 10 m x 10 m wall at 2.5 mm).
constexpr long long kMaxPlaneTextureCells = 16LL << 20;

// The texture of a w x h metre plane. Throws InputError as Check(), field
// "size" for a non-positive or non-finite size, and field "cell_size" when
// the plane would need more than kMaxPlaneTextureCells cells.
BoardTexture MakePlaneTexture(double width, double height, const PlaneTextureOptions& options);

}  // namespace rigcal
