// Sub-pixel corner refinement by fitting an edge model to the image around
// the corner (least squares, Levenberg-Marquardt), with the position's
// standard deviation from the fit.
//
// X-junction (checkerboard corners; the tag corners of a Kalibr AprilGrid,
// where each tag touches a black corner square at a point):
//   I(p) = a + b * S(k * n1.(p - c)) * S(k * n2.(p - c)),   S = tanh,
// over the pixels p within `radius_px` of the initial position, where c is
// the junction (pixels), n1 = (cos t1, sin t1) and n2 = (cos t2, sin t2) the
// normals of the two edges through it, a the mean grey level, b half the
// contrast and 1/k the edge width (blur). The pattern is point-symmetric
// about c, so a profile S that differs from the true blur does not bias c.
//
// L-corner (the outer corner of a dark square on a light background, e.g.
// the 1-bit-border AprilTag grid):
//   I(p) = a + b * H(k * n1.(p - c)) * H(k * n2.(p - c)),   H = (1 + tanh) / 2,
// with n1, n2 pointing into the dark square.
//
// Pixel positions use OpenCV's convention (pixel centres at integers).
#pragma once

#include <array>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

namespace rigcal {

enum class CornerModel { kXJunction, kLCorner };

struct CornerRefinementOptions {
  CornerModel model = CornerModel::kXJunction;
  // Window of pixels entering the fit. With window_extent = 0: the disc of
  // radius_px around the initial estimate. With window_extent > 0: the
  // parallelogram {c0 + a e1 + b e2 : |a|, |b| <= window_extent} spanned by
  // the given edge vectors e1, e2 (their lengths matter: pass the vectors to
  // the neighbouring corners), which follows perspective foreshortening, with
  // its half-diagonals capped at radius_px. Keep the window inside the
  // pattern's clean neighbourhood (e.g. 0.18 of a tag side for the Kalibr
  // grid, whose tag border is 0.2 of the side).
  double radius_px = 4.0;   // pixels, in [1.5, 30]
  double window_extent = 0.0;  // fraction of the edge vectors, in [0, 0.5]
  // With window_extent > 0: when > 0, only the cross along the two edges enters the fit,
  // the pixels c0 + a e1 + b e2 with |a| <= cross_half_width or |b| <= cross_half_width
  // (fractions of the edge vectors, in [0, 0.5]). For ChArUco corners, whose white squares
  // hold a marker beyond a margin: the cross stays in the margin, the window's reach
  // along the edges does not.
  double cross_half_width = 0.0;
  int max_iterations = 12;       // Levenberg-Marquardt iterations per pass, >= 1
  // A fit whose corner moves more than this from the initial estimate fails,
  // as a fraction of the window's smaller half-width; in (0, 2].
  double max_shift_fraction = 0.75;
  double min_contrast = 8.0;     // minimum |2b|, grey levels, >= 0
  // Minimum angle between the two edges, degrees, in [1, 89].
  double min_edge_angle_deg = 15.0;
  // Maximum RMS residual relative to the contrast |2b|, in (0, 1].
  double max_relative_residual = 0.2;
  // Refit once around the converged position when it moved more than this,
  // pixels (keeps the window centred, which keeps the estimate unbiased).
  double recenter_threshold_px = 0.15;

  void Check() const;  // throws InputError (field "corner_refinement.<name>")
};

struct CornerRefinementResult {
  bool ok = false;
  Eigen::Vector2d pixel{0.0, 0.0};  // refined corner (the initial one when !ok)
  double sigma_px = 0.0;  // sqrt(trace(cov(c)) / 2), pixels; 0 when !ok
  double contrast = 0.0;  // |2b|, grey levels
  double edge_width_px = 0.0;  // 1/k
  double relative_residual = 0.0;  // RMS residual / contrast
  // Edge normals' angles t1, t2, radians.
  double angle1 = 0.0;
  double angle2 = 0.0;
};

// Refines `initial` in the 8-bit single-channel `gray`. `edge_dir1`,
// `edge_dir2` are approximate directions of the two edges through the corner
// (any sign; lengths matter only with window_extent > 0); for the L-corner
// they must point along the dark square's edges away from the corner. Never throws on image content: a
// failed fit (window off the image, no convergence, low contrast, moved too
// far, edges nearly parallel, poor residual) returns ok = false.
CornerRefinementResult RefineCorner(const cv::Mat& gray, const Eigen::Vector2d& initial,
                                    const Eigen::Vector2d& edge_dir1,
                                    const Eigen::Vector2d& edge_dir2,
                                    const CornerRefinementOptions& options);

// Edge refinement of the outer corners of a dark quadrilateral on a light
// background (the 1-bit-border AprilTag: its corners are L-corners, for which
// no local corner model is unbiased, as a blurred wedge whose edges are not
// perpendicular is no product of edge profiles). Each side is fitted on its
// own, then the corners are the intersections of neighbouring sides:
//   I(p) = A + B * P(d),   d = t - (t0 + t1 s + t2 s^2 / L)
// over a strip along the side (s along it from one end, t across it,
// pixels), with P the exact profile of a straight step seen through a square
// pixel (box) and a Gaussian blur of standard deviation `blur` (fitted):
// unbiased for any edge orientation and any sharpness. The quadratic term
// follows lens distortion's bending of the side. The strip leaves out the
// sides' ends and, inside the square, stays within half the dark border's
// width (`border_fraction` of the side: 1/8 for the stock tag) so that the
// data cells do not enter.
struct QuadEdgeRefinementOptions {
  double border_fraction = 0.125;  // dark border width / side, in (0, 0.5)
  double min_half_width_px = 1.5;  // strip half-width at least this, pixels (>= 0.5)
  int max_iterations = 15;         // Levenberg-Marquardt iterations per side (>= 1)
  double min_contrast = 8.0;       // minimum |B|, grey levels
  // A corner moving further than this from its initial position fails, pixels (> 0).
  double max_shift_px = 1.5;
  void Check() const;  // throws InputError (field "quad_edge_refinement.<name>")
};

struct QuadEdgeRefinementResult {
  std::array<bool, 4> ok{{false, false, false, false}};
  std::array<Eigen::Vector2d, 4> corners;  // refined (the initial ones where !ok), pixels
  std::array<double, 4> sigma_px{{0, 0, 0, 0}};  // sqrt(trace(cov) / 2), 0 where !ok
};

// `corners`: the quadrilateral's corners in order around it (either
// winding), within about a pixel. Never throws on image content: corners
// whose sides fail (too short, off the image, no convergence, low contrast,
// moved too far) come back with ok = false.
QuadEdgeRefinementResult RefineQuadByEdges(const cv::Mat& gray, const std::array<Eigen::Vector2d, 4>& corners,
                                           const QuadEdgeRefinementOptions& options);

}  // namespace rigcal
