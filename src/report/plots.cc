#include "rigcal/report/plots.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <memory>

#include <plplot/plstream.h>

#include "rigcal/util/atomic_file.h"
#include "rigcal/util/cleanup.h"
#include "rigcal/util/error.h"

namespace rigcal {
namespace {

// Colour map 0 entries used below (PLplot's default map draws axes in red).
enum Colour {
  kBackground = 0,
  kAxes = 1,
  kBlue = 2,
  kOrange = 3,
  kGrey = 4,
  kGreen = 5,
  kRed = 6,
  kPurple = 7
};

// A PLplot stream drawing into a temporary PNG; Finish() returns its bytes.
class PngCanvas {
 public:
  explicit PngCanvas(const PlotStyle& style) {
    // In $TMPDIR (or /tmp), registered for removal if the run is interrupted.
    std::error_code ec;
    std::filesystem::path dir = std::filesystem::temp_directory_path(ec);
    if (ec) dir = "/tmp";
    std::string tmpl = (dir / "rigcal_plot_XXXXXX").string();
    std::vector<char> name(tmpl.begin(), tmpl.end());
    name.push_back('\0');
    const int fd = mkstemp(name.data());
    RIGCAL_CHECK(fd >= 0) << "cannot create a temporary file for a plot in " << dir.string();
    ::close(fd);
    path_ = name.data();
    cleanup_ = RegisterCleanup(path_);  // removed if the run is interrupted
    pls_ = std::make_unique<plstream>();
    pls_->sdev("pngcairo");
    pls_->sfnam(path_.c_str());
    pls_->spage(0.0, 0.0, style.width_px, style.height_px, 0, 0);
    pls_->scol0(kBackground, 255, 255, 255);
    pls_->scol0(kAxes, 0, 0, 0);
    pls_->scol0(kBlue, 31, 119, 180);
    pls_->scol0(kOrange, 255, 127, 14);
    pls_->scol0(kGrey, 160, 160, 160);
    pls_->scol0(kGreen, 44, 160, 44);
    pls_->scol0(kRed, 214, 39, 40);
    pls_->scol0(kPurple, 148, 103, 189);
    pls_->init();
    // Characters at 1.1x PLplot's default (readable at the report's plot sizes), and numeric
    // labels written out up to 6 digits (0.0005, 1200) instead of PLplot's "(x10^-4)"
    // multiplier at the corner of the axis, which readers miss.
    pls_->schr(0.0, 1.1);
    pls_->sxax(6, 0);
    pls_->syax(6, 0);
  }
  ~PngCanvas() {
    std::remove(path_.c_str());
    UnregisterCleanup(cleanup_);
  }
  PngCanvas(const PngCanvas&) = delete;
  PngCanvas& operator=(const PngCanvas&) = delete;

  plstream& pls() { return *pls_; }

  void Frame(double x0, double x1, double y0, double y1, const PlotStyle& style, int axis = 0) {
    pls_->col0(kAxes);
    pls_->env(x0, x1, y0, y1, 0, axis);
    pls_->lab(style.x_label.c_str(), style.y_label.c_str(), style.title.c_str());
  }

  std::string Finish() {
    pls_.reset();  // plend1: flushes and closes the PNG
    std::string bytes = ReadFileToString(path_);
    RIGCAL_CHECK(bytes.size() > 8 && bytes.compare(1, 3, "PNG") == 0)
        << "PLplot did not write a PNG (is plplot-driver-cairo installed?)";
    return bytes;
  }

 private:
  std::string path_;
  int cleanup_ = -1;
  std::unique_ptr<plstream> pls_;
};

// Data range of one panel: x from the panel or the data; y over the points inside x.
struct Range {
  double x0, x1, y0, y1;
};

Range PanelRange(const LinePanel& panel) {
  double x0 = panel.x_min, x1 = panel.x_max;
  if (!std::isfinite(x0) || !std::isfinite(x1)) {
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& s : panel.series) {
      for (double x : s.x) {
        if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
      }
    }
    if (!std::isfinite(lo)) lo = 0.0, hi = 1.0;
    if (!std::isfinite(x0)) x0 = lo;
    if (!std::isfinite(x1)) x1 = hi;
  }
  if (x1 <= x0) x1 = x0 + 1.0;
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& s : panel.series) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      const double y = s.y[i];
      if (!(s.x[i] >= x0 && s.x[i] <= x1) || !std::isfinite(y) || (panel.log_y && y <= 0.0)) {
        continue;
      }
      lo = std::min(lo, y);
      hi = std::max(hi, y);
    }
  }
  if (!std::isfinite(lo)) lo = panel.log_y ? 1.0 : 0.0, hi = panel.log_y ? 10.0 : 1.0;
  if (panel.log_y) {
    lo = std::log10(lo);
    hi = std::log10(hi);
    const double pad = std::max(0.05 * (hi - lo), 0.05);
    lo -= pad;
    hi += pad;
  } else {
    const double pad = hi > lo ? 0.08 * (hi - lo) : std::max(0.1 * std::abs(hi), 1e-12);
    lo = std::min(lo - pad, lo >= 0.0 ? 0.0 : lo - pad);
    hi += pad;
  }
  if (std::isfinite(panel.y_min)) lo = panel.log_y ? std::log10(panel.y_min) : panel.y_min;
  if (std::isfinite(panel.y_max)) hi = panel.log_y ? std::log10(panel.y_max) : panel.y_max;
  if (hi <= lo) hi = lo + 1.0;
  return {x0, x1, lo, hi};
}

void DrawPanel(plstream& pls, const LinePanel& panel, double vx0, double vx1, double vy0,
               double vy1) {
  static const int kPalette[] = {kBlue, kOrange, kGreen, kRed, kPurple, kGrey};
  static const int kSymbols[] = {4, 17, 13, 2, 5, 11};  // circle, dot, triangle, +, x, diamond
  const Range r = PanelRange(panel);
  pls.vpor(vx0, vx1, vy0, vy1);
  pls.wind(r.x0, r.x1, r.y0, r.y1);
  pls.lsty(1);
  pls.col0(kGrey);
  pls.box("g", 0.0, 0, "g", 0.0, 0);
  pls.col0(kAxes);
  pls.box("bcnst", 0.0, 0, panel.log_y ? "bcnstvl" : "bcnstv", 0.0, 0);
  pls.lab(panel.x_label.c_str(), "", panel.title.c_str());
  pls.mtex("l", 6.0, 0.5, 0.5, panel.y_label.c_str());  // clear of 6-digit tick labels
  pls.ssym(0.0, 0.6);
  // PLplot clips to the viewport: points outside the x range (close-ups) are cut off.
  for (size_t k = 0; k < panel.series.size(); ++k) {
    const LineSeries& s = panel.series[k];
    const int colour = kPalette[((s.colour % 6) + 6) % 6];
    pls.ssym(0.0, s.lines ? 0.6 : 1.6);
    pls.col0(colour);
    pls.lsty(std::max(1, std::min(8, s.line_style)));
    std::vector<PLFLT> xs, ys;
    const auto flush = [&]() {
      if (s.lines && xs.size() >= 2) {
        pls.line(static_cast<PLINT>(xs.size()), xs.data(), ys.data());
      }
      if (s.markers && !xs.empty()) {
        pls.lsty(1);
        // Markers alone carry the plot: large filled dots (symbol 17), whatever the colour.
        pls.poin(static_cast<PLINT>(xs.size()), xs.data(), ys.data(),
                 s.lines ? kSymbols[((s.colour % 6) + 6) % 6] : 17);
        pls.lsty(std::max(1, std::min(8, s.line_style)));
      }
      xs.clear();
      ys.clear();
    };
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      const double y = s.y[i];
      if (!std::isfinite(s.x[i]) || !std::isfinite(y) || (panel.log_y && y <= 0.0)) {
        flush();
        continue;
      }
      xs.push_back(s.x[i]);
      ys.push_back(panel.log_y ? std::log10(y) : y);
    }
    flush();
  }
  pls.lsty(1);
}

// Legend of `panel` in the page region [x0, x1] x [y0, y1] (normalised page coordinates): a
// short line (and marker) and the name per series, top down.
void DrawLegend(plstream& pls, const LinePanel& panel, double x0, double x1, double y0,
                double y1) {
  static const int kPalette[] = {kBlue, kOrange, kGreen, kRed, kPurple, kGrey};
  static const int kSymbols[] = {4, 17, 13, 2, 5, 11};
  pls.vpor(x0, x1, y0, y1);
  pls.wind(0.0, 1.0, 0.0, 1.0);
  for (size_t k = 0; k < panel.series.size(); ++k) {
    const LineSeries& s = panel.series[k];
    const double y = 1.0 - 0.07 * (k + 1);  // one line of 1.1x characters apart
    PLFLT lx[2] = {0.0, 0.22}, ly[2] = {y, y};
    pls.col0(kPalette[((s.colour % 6) + 6) % 6]);
    pls.lsty(std::max(1, std::min(8, s.line_style)));
    if (s.lines) pls.line(2, lx, ly);
    pls.lsty(1);
    if (s.markers) {
      PLFLT mx[1] = {0.11}, my[1] = {y};
      pls.ssym(0.0, s.lines ? 0.6 : 1.6);
      pls.poin(1, mx, my, s.lines ? kSymbols[((s.colour % 6) + 6) % 6] : 17);
    }
    pls.col0(kAxes);
    pls.ptex(0.27, y, 1.0, 0.0, 0.0, s.name.c_str());
  }
}

}  // namespace

std::string LinePlotPng(const std::vector<LinePanel>& panels, const PlotStyle& style) {
  RIGCAL_CHECK(!panels.empty()) << "a line plot needs at least one panel";
  PngCanvas canvas(style);
  plstream& pls = canvas.pls();
  pls.adv(0);
  const int n = static_cast<int>(panels.size());
  const LinePanel* legend = nullptr;
  for (const LinePanel& p : panels) {
    if (p.legend && !p.series.empty() && legend == nullptr) legend = &p;
  }
  // Legend in its own column on the right, so that it never hides a curve.
  const double left = 0.15, gap = 0.09, bottom = 0.14;
  const double right = legend != nullptr ? 0.80 : 0.98;
  const double top = style.title.empty() ? 0.92 : 0.84;
  const double w = (right - left - gap * (n - 1)) / n;
  for (int i = 0; i < n; ++i) {
    const double x0 = left + i * (w + gap);
    DrawPanel(pls, panels[i], x0, x0 + w, bottom, top);
  }
  if (legend != nullptr) DrawLegend(pls, *legend, 0.82, 0.99, bottom, top);
  if (!style.title.empty()) {
    pls.vpor(0.0, 1.0, 0.0, 1.0);
    pls.wind(0.0, 1.0, 0.0, 1.0);
    pls.col0(kAxes);
    pls.ptex(0.5, 0.96, 1.0, 0.0, 0.5, style.title.c_str());
  }
  return canvas.Finish();
}

std::string ScatterPlotPng(const std::vector<Eigen::Vector2d>& points, const PlotStyle& style) {
  PngCanvas canvas(style);
  double r = 0.1;
  for (const auto& p : points) r = std::max({r, std::abs(p.x()), std::abs(p.y())});
  r *= 1.1;
  canvas.Frame(-r, r, -r, r, style, 1);
  std::vector<PLFLT> x, y;
  for (const auto& p : points) {
    x.push_back(p.x());
    y.push_back(p.y());
  }
  canvas.pls().col0(kBlue);
  if (!x.empty()) canvas.pls().poin(static_cast<PLINT>(x.size()), x.data(), y.data(), 1);
  return canvas.Finish();
}

std::string ResidualFieldPng(const std::vector<Eigen::Vector2d>& pixels,
                             const std::vector<Eigen::Vector2d>& residuals, int width, int height,
                             int cell_px, const PlotStyle& style, double* arrow_scale) {
  RIGCAL_CHECK(width > 0 && height > 0 && cell_px > 0);
  RIGCAL_CHECK_EQ(pixels.size(), residuals.size());
  const int nx = (width + cell_px - 1) / cell_px, ny = (height + cell_px - 1) / cell_px;
  std::vector<Eigen::Vector2d> sum(nx * ny, Eigen::Vector2d::Zero());
  std::vector<int> count(nx * ny, 0);
  for (size_t k = 0; k < pixels.size(); ++k) {
    const int i = static_cast<int>(std::floor(pixels[k].x() / cell_px));
    const int j = static_cast<int>(std::floor(pixels[k].y() / cell_px));
    if (i < 0 || j < 0 || i >= nx || j >= ny) continue;
    sum[j * nx + i] += residuals[k];
    ++count[j * nx + i];
  }
  std::vector<double> lengths;
  for (int c = 0; c < nx * ny; ++c) {
    if (count[c] >= 3) lengths.push_back((sum[c] / count[c]).norm());
  }
  // The 90th percentile of the mean residuals is drawn 0.9 cell long (the few cells at the
  // image's edge where an under-fitted lens is far off would otherwise shrink the rest to
  // dots); arrows are clipped at 1.5 cells.
  double typical = 0.0;
  if (!lengths.empty()) {
    const size_t k = lengths.size() * 9 / 10;
    std::nth_element(lengths.begin(), lengths.begin() + k, lengths.end());
    typical = lengths[k];
  }
  const double scale = typical > 0.0 ? 0.9 * cell_px / typical : 1.0;
  if (arrow_scale != nullptr) *arrow_scale = scale;
  PngCanvas canvas(style);
  plstream& pls = canvas.pls();
  pls.adv(0);
  pls.vpas(0.1, 0.9, 0.12, 0.9, static_cast<double>(height) / width);
  pls.wind(0, width, height, 0);  // y down, as in the image
  pls.col0(kAxes);
  pls.box("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
  pls.lab(style.x_label.c_str(), style.y_label.c_str(), style.title.c_str());
  pls.col0(kRed);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const int c = j * nx + i;
      if (count[c] < 3) continue;
      const Eigen::Vector2d base((i + 0.5) * cell_px, (j + 0.5) * cell_px);
      Eigen::Vector2d d = scale * sum[c] / count[c];
      if (d.norm() > 1.5 * cell_px) d *= 1.5 * cell_px / d.norm();
      const Eigen::Vector2d tip = base + d;
      pls.join(base.x(), base.y(), tip.x(), tip.y());
      if (d.norm() > 1e-9) {  // a small head: two strokes back from the tip
        const Eigen::Vector2d back = -0.3 * d;
        const Eigen::Vector2d side(-back.y() * 0.5, back.x() * 0.5);
        pls.join(tip.x(), tip.y(), tip.x() + back.x() + side.x(), tip.y() + back.y() + side.y());
        pls.join(tip.x(), tip.y(), tip.x() + back.x() - side.x(), tip.y() + back.y() - side.y());
      }
    }
  }
  return canvas.Finish();
}

std::string HeatMapPng(const std::vector<Eigen::Vector2d>& points, int width, int height,
                       int cell_px, const PlotStyle& style) {
  RIGCAL_CHECK(width > 0 && height > 0 && cell_px > 0);
  const int nx = (width + cell_px - 1) / cell_px, ny = (height + cell_px - 1) / cell_px;
  std::vector<std::vector<PLFLT>> counts(nx, std::vector<PLFLT>(ny, 0.0));
  double max_count = 1.0;
  for (const auto& p : points) {
    const int i = static_cast<int>(std::floor(p.x() / cell_px));
    const int j = static_cast<int>(std::floor(p.y() / cell_px));
    if (i < 0 || j < 0 || i >= nx || j >= ny) continue;
    max_count = std::max(max_count, ++counts[i][j]);
  }
  std::vector<PLFLT*> rows(nx);
  for (int i = 0; i < nx; ++i) rows[i] = counts[i].data();
  PngCanvas canvas(style);
  PLINT n_levels = 2;
  PLFLT pos[2] = {0.0, 1.0}, red[2] = {1.0, 0.8}, green[2] = {1.0, 0.1}, blue[2] = {1.0, 0.1};
  canvas.pls().scmap1l(true, n_levels, pos, red, green, blue, nullptr);
  // Window with y reversed, so that image row 0 is at the top as in the image.
  plstream& pls = canvas.pls();
  pls.adv(0);
  pls.vpas(0.1, 0.84, 0.12, 0.9, static_cast<double>(height) / width);
  pls.wind(0, width, height, 0);
  pls.image(rows.data(), nx, ny, 0, width, 0, height, 0, max_count, 0, width, 0, height);
  pls.col0(kAxes);
  pls.box("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
  pls.lab(style.x_label.c_str(), style.y_label.c_str(), style.title.c_str());
  // Colour bar: corners per cell, 0 (white) to the fullest cell, beside the map.
  PLFLT xmin, xmax, ymin, ymax;
  pls.gvpd(xmin, xmax, ymin, ymax);
  constexpr int kSteps = 64;
  std::vector<PLFLT> ramp(kSteps);
  for (int i = 0; i < kSteps; ++i) ramp[i] = max_count * i / (kSteps - 1.0);
  PLFLT* ramp_rows[1] = {ramp.data()};
  pls.vpor(0.88, 0.91, ymin, ymax);
  pls.wind(0.0, 1.0, 0.0, max_count);
  pls.image(ramp_rows, 1, kSteps, 0.0, 1.0, 0.0, max_count, 0, max_count, 0.0, 1.0, 0.0,
            max_count);
  pls.col0(kAxes);
  pls.box("bc", 0.0, 0, "bcmstv", 0.0, 0);
  pls.mtex("r", 4.0, 0.5, 0.5, "corners per cell");
  return canvas.Finish();
}

std::string HistogramPng(const std::vector<double>& values, double lo, double hi, int bins,
                         const PlotStyle& style) {
  RIGCAL_CHECK(hi > lo && bins > 0);
  std::vector<double> counts(bins, 0.0);
  for (double v : values) {
    if (!(v >= lo && v < hi)) continue;
    counts[std::min(bins - 1, static_cast<int>((v - lo) / (hi - lo) * bins))] += 1.0;
  }
  const double top = std::max(1.0, *std::max_element(counts.begin(), counts.end())) * 1.1;
  PngCanvas canvas(style);
  canvas.Frame(lo, hi, 0.0, top, style);
  const double w = (hi - lo) / bins;
  for (int i = 0; i < bins; ++i) {
    if (counts[i] <= 0.0) continue;
    PLFLT x[4] = {lo + i * w, lo + i * w, lo + (i + 1) * w, lo + (i + 1) * w};
    PLFLT y[4] = {0.0, counts[i], counts[i], 0.0};
    canvas.pls().col0(kBlue);
    canvas.pls().fill(4, x, y);
    canvas.pls().col0(kAxes);
    canvas.pls().line(4, x, y);
  }
  return canvas.Finish();
}

std::string GroupedBarsPng(const std::vector<std::string>& labels,
                           const std::vector<std::string>& series_names,
                           const std::vector<std::vector<double>>& values,
                           const PlotStyle& style) {
  const int n = static_cast<int>(labels.size());
  const int s = static_cast<int>(series_names.size());
  RIGCAL_CHECK(n > 0 && s > 0 && static_cast<int>(values.size()) == s);
  double top = 0.0;
  for (const auto& series : values) {
    for (double v : series) {
      if (std::isfinite(v)) top = std::max(top, v);
    }
  }
  top = top > 0.0 ? 1.45 * top : 1.0;  // headroom for the legend
  PngCanvas canvas(style);
  canvas.pls().col0(kAxes);
  canvas.pls().env(0.0, n, 0.0, top, 0, -2);
  canvas.pls().box("bc", 0.0, 0, "bcnstv", 0.0, 0);
  canvas.pls().lab("", style.y_label.c_str(), style.title.c_str());
  const int colours[] = {kBlue, kOrange, kGrey};
  const double bar = 0.8 / s;
  for (int i = 0; i < n; ++i) {
    canvas.pls().col0(kAxes);
    canvas.pls().mtex("b", 1.5, (i + 0.5) / n, 0.5, labels[i].c_str());
    for (int k = 0; k < s; ++k) {
      const double v = values[k].at(i);
      const double x0 = i + 0.1 + k * bar;
      if (!std::isfinite(v)) {
        canvas.pls().col0(kAxes);
        canvas.pls().ptex(x0 + bar / 2, 0.03 * top, 1.0, 0.0, 0.5, "n/a");
        continue;
      }
      PLFLT x[4] = {x0, x0, x0 + bar, x0 + bar}, y[4] = {0.0, v, v, 0.0};
      canvas.pls().col0(colours[k % 3]);
      canvas.pls().fill(4, x, y);
    }
  }
  // Legend in the top-left corner: a filled swatch in the series' colour and its name.
  for (int k = 0; k < s; ++k) {
    const double y1 = top * (0.97 - 0.075 * k), y0 = y1 - 0.045 * top;
    const double x0 = 0.03 * n, x1 = x0 + 0.05 * n;
    PLFLT x[4] = {x0, x0, x1, x1}, y[4] = {y0, y1, y1, y0};
    canvas.pls().col0(colours[k % 3]);
    canvas.pls().fill(4, x, y);
    canvas.pls().col0(kAxes);
    canvas.pls().ptex(x1 + 0.02 * n, 0.5 * (y0 + y1), 1.0, 0.0, 0.0, series_names[k].c_str());
  }
  return canvas.Finish();
}

}  // namespace rigcal
