#include "rigcal/render/plane_texture.h"

#include <cmath>
#include <string>

#include "rigcal/render/renderer.h"
#include "rigcal/util/error.h"

namespace rigcal {
namespace {

// Uniform in [0, 1) from a 64-bit hash.
double ToUniform(uint64_t h) { return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0); }

// Breaks 0, c, 2c, ..., ending exactly at `length` (a last step shorter than
// 1e-9 * c merges into the previous one).
std::vector<double> UniformBreaks(double length, double cell) {
  std::vector<double> breaks;
  for (long long k = 0;; ++k) {
    const double x = static_cast<double>(k) * cell;
    if (x >= length - 1e-9 * cell) break;
    breaks.push_back(x);
  }
  breaks.push_back(length);
  return breaks;
}

}  // namespace

void PlaneTextureOptions::Check() const {
  if (!(cell_size >= 1e-4 && cell_size <= 10.0)) {
    throw InputError("", "cell_size",
                     "is " + std::to_string(cell_size) + "; expected 1e-4..10 metres");
  }
  if (levels < 1 || levels > 10) {
    throw InputError("", "levels", "is " + std::to_string(levels) + "; expected 1..10");
  }
  if (!(split_probability >= 0.0 && split_probability <= 1.0)) {
    throw InputError(
        "", "split_probability",
        "is " + std::to_string(split_probability) + "; expected a probability in [0, 1]");
  }
}

BoardTexture MakePlaneTexture(double width, double height, const PlaneTextureOptions& options) {
  options.Check();
  if (!(width > 0.0 && height > 0.0 && std::isfinite(width) && std::isfinite(height))) {
    throw InputError("", "size", "expected a width and height > 0 metres");
  }
  const double cells = std::ceil(width / options.cell_size) * std::ceil(height / options.cell_size);
  if (cells > static_cast<double>(kMaxPlaneTextureCells)) {
    throw InputError("", "cell_size",
                     "gives " + std::to_string(static_cast<long long>(cells)) + " cells; at most " +
                         std::to_string(kMaxPlaneTextureCells) + " (use larger cells)");
  }
  BoardTexture texture;
  texture.x_breaks = UniformBreaks(width, options.cell_size);
  texture.y_breaks = UniformBreaks(height, options.cell_size);
  const int nx = texture.NumCellsX(), ny = texture.NumCellsY();
  texture.albedo.resize(static_cast<size_t>(nx) * ny);
  const int top = options.levels - 1;
  // The hash of a cell's block at level l depends only on (l, i >> l, j >> l).
  // Probabilities are compared with 53-bit uniforms, so 0 and 1 are exact.
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      int level = top;
      for (; level > 0; --level) {
        const uint64_t h =
            MixSeed(options.seed, static_cast<uint64_t>(2 * level),
                    static_cast<uint64_t>(i >> level), static_cast<uint64_t>(j >> level));
        if (!(ToUniform(h) < options.split_probability)) break;  // a leaf at this level
      }
      const double u =
          ToUniform(MixSeed(options.seed, static_cast<uint64_t>(2 * level + 1),
                            static_cast<uint64_t>(i >> level), static_cast<uint64_t>(j >> level)));
      const double s = 2.0 * u - 1.0;
      const double a = 0.5 + 0.5 * std::copysign(std::pow(std::abs(s), 0.6), s);
      texture.albedo[static_cast<size_t>(j) * nx + i] = static_cast<float>(0.04 + 0.92 * a);
    }
  }
  return texture;
}

}  // namespace rigcal
