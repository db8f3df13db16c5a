// Exact area integration of a board texture over a pixel footprint: the
// anti-aliasing of rigcal's renderer. A pixel is the square
// [u-0.5, u+0.5] x [v-0.5, v+0.5] (OpenCV convention); its four corners are
// unprojected and intersected with the board plane, giving a quadrilateral in
// the board frame. Clipping that quadrilateral against the texture's cells
// gives each cell's exact share of the pixel, i.e. a box filter over the
// pixel. The only approximations are the straight edges of the footprint
// (lens distortion bends them by ~1e-4 px over one pixel) and the area
// weighting in the board plane instead of the image plane (a relative
// weight change of ~1e-3 across one pixel under strong perspective): both
// far below 0.01 px of edge position.
#pragma once

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "rigcal/render/board_texture.h"

namespace rigcal {

// Signed area (counter-clockwise positive) of a polygon.
double PolygonArea(const Eigen::Vector2d* points, int num_points);

// Signed area (the polygon's orientation) of a simple polygon's intersection with a disc:
// exact, by splitting each edge's triangle with the centre at the circle.
double PolygonDiscArea(const Eigen::Vector2d* points, int num_points,
                       const Eigen::Vector2d& center, double radius);

struct FootprintIntegral {
  double area = 0.0;          // |area| of the footprint, m^2
  double covered_area = 0.0;  // part of it on the sheet, m^2
  double albedo_sum = 0.0;    // integral of the albedo over the covered part, m^2
  // Share of the footprint on the sheet, in [0, 1].
  double Coverage() const { return area > 0.0 ? covered_area / area : 0.0; }
  // Mean albedo over the covered part (0 when nothing is covered).
  double MeanAlbedo() const { return covered_area > 0.0 ? albedo_sum / covered_area : 0.0; }
};

// Integrates `texture` over the convex quadrilateral `quad` (board frame,
// metres, either orientation). With `back_side`, the sheet is uniformly
// texture.back_albedo. Footprints spanning more than `max_cells` cells (a board
// seen edge-on) are point-sampled at the quad's centroid instead. Discs (circle
// grids) are integrated exactly over the footprint's part inside them (a footprint
// reaching past the sheet's edge never meets a disc, which lie inside the sheet).
FootprintIntegral IntegrateFootprint(const BoardTexture& texture,
                                     const std::array<Eigen::Vector2d, 4>& quad, bool back_side,
                                     int max_cells = 4096);

}  // namespace rigcal
