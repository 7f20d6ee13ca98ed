#pragma once
// The highlight mask M(u, v): anti-aliased area coverage of a filled shape, optionally
// feathered, on a raster whose resolution the caller chooses (e.g. 2N x N for N-texel
// cube faces; texels are square when width == 2 * height).
//
// Raster grid: column i covers u in [i/W, (i+1)/W), row j covers v in [j/H, (j+1)/H),
// rows counted from the bottom (v = 0). Only the rows the shape can touch are stored
// (rowBegin .. rowBegin + rowCount - 1); they may lie outside [0, H) when the shape
// reaches off the sphere, so that a vertical offset can bring those parts in.
// Columns wrap: every stored row holds all W columns with the copies (u + k) folded in.

#include <cmath>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "glint/shape/shape.hpp"
#include "rule/texture_space.hpp"

namespace glint {

struct MaskRaster {
    int width = 0;      // W: texels across u in [0, 1)
    int height = 0;     // H: texels across v in [0, 1]
    int rowBegin = 0;   // first stored row (may be negative)
    int rowCount = 0;   // number of stored rows
    std::vector<float> values;   // rowCount * width, row rowBegin first

    // The shape's extent in (u, v) including feathering, unwrapped: uMin may be < 0 and
    // uMax > 1. Empty masks have uMin > uMax. Used to skip texels the mask can't reach.
    double uMin = 1.0, uMax = 0.0, vMin = 1.0, vMax = 0.0;

    bool empty() const { return rowCount == 0; }

    // Texel value; column wraps modulo W, rows outside the stored ones are 0.
    float at(int column, int row) const;

    // Bilinear sample at (u, v) with texel centres at ((i + 0.5)/W, (j + 0.5)/H);
    // wraps in u, 0 beyond the stored rows. Inline: it is the baker's inner loop.
    float sample(double u, double v) const;
};

// The sampling is the one the shaders run (core/src/rule/texture_space.glsl
// glintSampleMask), here in double coordinates.
inline float MaskRaster::sample(double u, double v) const {
    const rule::precise::MaskView view{values.data(), width, height, rowBegin, rowCount};
    return rule::precise::glintSampleMask(view, 0, glm::dvec2(u, v));
}


struct MaskOptions {
    int width = 1024;
    int height = 512;
    // Feather width in units of v (1 = the canvas height). 0 = hard anti-aliased edge.
    // The coverage is convolved with a tent of half-width `softness` (two box passes
    // of width softness), so values farther than `softness` from an edge are unchanged.
    double softness = 0.0;
    // Flattening tolerance for smooth segments, in texels.
    double flattenTolerance = 0.05;
};

// Rasterizes the shape's non-zero fill with exact area coverage: 1 inside, 0 outside
// away from edges, the covered fraction of each texel on edges (clamped to [0, 1]).
MaskRaster rasterizeMask(const Shape& shape, const MaskOptions& options);

// What rasterizeMask and rasterizePolygons throw for a shape too large for the raster;
// what() is checkMaskSize's reason.
class MaskTooLarge : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

// Why rasterizeMask(shape, options) would refuse the shape as too large for the raster
// (too many texels to store or to visit: a shape spanning many canvas units at a large
// mask height), or nothing when it fits. The same computation rasterizeMask makes.
std::optional<std::string> checkMaskSize(const Shape& shape, const MaskOptions& options);
MaskRaster rasterizePolygons(const std::vector<Polygon>& polygons, const MaskOptions& options);

}  // namespace glint
