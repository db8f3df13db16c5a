// PNG plots for the HTML report, drawn with PLplot's cairo PNG device
// (headless; Debian's plplot-driver-cairo). Each function returns the PNG
// file's bytes; it throws CheckError when PLplot cannot produce them.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace rigcal {

struct PlotStyle {
  int width_px = 640;
  int height_px = 420;
  std::string title;
  std::string x_label;
  std::string y_label;
};

// Scatter of 2D points (e.g. reprojection residuals, px); the axes are
// symmetric about 0 and equal in scale.
std::string ScatterPlotPng(const std::vector<Eigen::Vector2d>& points, const PlotStyle& style);

// 2D histogram of points over [0, width] x [0, height] (e.g. corner
// coverage of an image), cells of `cell_px`, y pointing down as in images.
std::string HeatMapPng(const std::vector<Eigen::Vector2d>& points, int width, int height,
                       int cell_px, const PlotStyle& style);

// Histogram of values in [lo, hi) with `bins` bins.
// The mean residual vector of each cell_px x cell_px cell of the image (cells with at
// least 3 residuals), drawn as an arrow from the cell's centre, y down as in the image.
// Arrows are scaled so that the 90th percentile of the cells' means is 0.9 cell long, and
// clipped at 1.5 cells; `*arrow_scale` (optional) gets the scale (pixels of arrow per pixel
// of residual) for the caption.
std::string ResidualFieldPng(const std::vector<Eigen::Vector2d>& pixels,
                             const std::vector<Eigen::Vector2d>& residuals, int width, int height,
                             int cell_px, const PlotStyle& style, double* arrow_scale = nullptr);

std::string HistogramPng(const std::vector<double>& values, double lo, double hi, int bins,
                         const PlotStyle& style);

// Grouped bars: for each label, one bar per series (e.g. estimator sigma and
// Table I prediction per model). Non-finite values are drawn as missing.
std::string GroupedBarsPng(const std::vector<std::string>& labels,
                           const std::vector<std::string>& series_names,
                           const std::vector<std::vector<double>>& values,  // [series][label]
                           const PlotStyle& style);

// One curve of a line plot. Points with a non-finite y (or y <= 0 on a log axis) break the line.
struct LineSeries {
  std::string name;  // legend text
  std::vector<double> x;
  std::vector<double> y;
  int colour = 0;       // palette index 0..5: blue, orange, green, red, purple, grey
  int line_style = 1;   // PLplot line style: 1 solid, 2 short dashes, 3 long dashes, ...
  bool markers = true;  // a symbol at each point
  bool lines = true;    // a line through the points (off: markers only)
};

// One panel of a line plot.
struct LinePanel {
  std::vector<LineSeries> series;
  std::string title;
  std::string x_label;
  std::string y_label;
  bool log_y = false;
  // Axis ranges; NaN: from the data (the y range over the points inside the x range).
  double x_min = std::numeric_limits<double>::quiet_NaN();
  double x_max = std::numeric_limits<double>::quiet_NaN();
  double y_min = std::numeric_limits<double>::quiet_NaN();
  double y_max = std::numeric_limits<double>::quiet_NaN();
  bool legend = true;  // series names in the panel's top-right corner
};

// Line plot: the panels side by side in one PNG of style.width_px x style.height_px (e.g. a
// full range and a close-up, as the paper's Fig. 4); style.title is the page title.
std::string LinePlotPng(const std::vector<LinePanel>& panels, const PlotStyle& style);

}  // namespace rigcal
