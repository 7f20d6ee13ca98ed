#include "glint/shape/mask.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>

namespace glint {

// ---------------------------------------------------------------------------------------
// MaskRaster lookups

float MaskRaster::at(int column, int row) const {
    const int r = row - rowBegin;
    if (r < 0 || r >= rowCount || width <= 0) return 0.0f;
    int c = column % width;
    if (c < 0) c += width;
    return values[static_cast<std::size_t>(r) * static_cast<std::size_t>(width) +
                  static_cast<std::size_t>(c)];
}

// ---------------------------------------------------------------------------------------
// Rasterization

namespace {

using glm::dvec2;

// Values this close to 0 or 1 are stored as exactly 0 or 1.
constexpr double kSnap = 1e-9;
// Upper bounds on one rasterization, so that an absurd shape (a coordinate of 1e12) fails
// with a message instead of exhausting memory: the work (copies x rows x columns) and the
// texels stored (rows x columns; about 24 bytes each while rasterizing).
constexpr double kMaxTexelWork = 4.0e9;
constexpr double kMaxTexels = 536870912.0;   // 2^29: one full canvas at height 16384

double snap(double value) {
    if (std::abs(value) <= kSnap) return 0.0;
    if (std::abs(value - 1.0) <= kSnap) return 1.0;
    return value;
}

void validate(const MaskOptions& options) {
    if (options.width <= 0 || options.height <= 0) {
        throw std::invalid_argument("mask: width and height must be > 0 (got " +
                                    std::to_string(options.width) + " x " +
                                    std::to_string(options.height) + ")");
    }
    if (!std::isfinite(options.softness) || options.softness < 0.0) {
        throw std::invalid_argument("mask: softness must be finite and >= 0");
    }
}

// A box of width r texels sampled on the texel grid: weight(d) is the overlap of the
// texel [d - 1/2, d + 1/2] with [-r/2, r/2], divided by r. That is `inner` for
// |d| <= m and `end` at |d| = m + 1 (a fractional end weight); the weights sum to 1.
struct Box {
    int m = 0;            // offsets |d| <= m carry the full weight
    double inner = 1.0;   // weight of each of them
    double end = 0.0;     // weight of the offsets +-(m + 1)
    int support = 0;      // largest |d| with a non-zero weight
};

Box makeBox(double r) {
    Box b;
    if (!(r > 1.0)) return b;   // narrower than a texel: the identity
    const double h = 0.5 * r;
    b.m = static_cast<int>(std::floor(h - 0.5));
    b.inner = 1.0 / r;
    const double e = h - (static_cast<double>(b.m) + 0.5);   // in [0, 1)
    b.end = e / r;
    b.support = b.end > 0.0 ? b.m + 1 : b.m;
    return b;
}

// One box pass along a periodic line of n values (a row, wrapping in u).
// `ext` and `prefix` are scratch.
void boxPassWrapped(const double* in, double* out, int n, const Box& box, std::vector<double>& ext,
                    std::vector<double>& prefix) {
    const int s = box.support;
    const std::size_t len = static_cast<std::size_t>(n) + 2 * static_cast<std::size_t>(s);
    ext.assign(len, 0.0);
    long long start = (-static_cast<long long>(s)) % n;
    if (start < 0) start += n;
    std::size_t src = static_cast<std::size_t>(start);
    const std::size_t count = static_cast<std::size_t>(n);
    for (std::size_t t = 0; t < len; ++t) {
        ext[t] = in[src];
        if (++src == count) src = 0;
    }
    prefix.resize(len + 1);
    prefix[0] = 0.0;
    for (std::size_t t = 0; t < len; ++t) prefix[t + 1] = prefix[t] + ext[t];
    const std::size_t m = static_cast<std::size_t>(box.m);
    for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
        const std::size_t centre = i + static_cast<std::size_t>(s);
        double sum = box.inner * (prefix[centre + m + 1] - prefix[centre - m]);
        if (box.end > 0.0) sum += box.end * (ext[centre - m - 1] + ext[centre + m + 1]);
        out[i] = sum;
    }
}

// The same box across rows: `rows` rows of `width` values, rows beyond them are 0.
// Works on whole rows at a time with a running row sum, so memory is read in order.
// (Rounding leaves residues of order 1e-16 where the sum should be exactly 0 or 1; the
// final snap removes them.)
void boxPassRows(const std::vector<double>& in, std::vector<double>& out, int rows, int width,
                 const Box& box, std::vector<double>& run) {
    const std::size_t w = static_cast<std::size_t>(width);
    const long long n = rows;
    const long long m = box.m;
    auto rowOf = [&](long long j) { return in.data() + static_cast<std::size_t>(j) * w; };
    // run = sum of rows j - m .. j + m (those that exist), starting at j = 0.
    run.assign(w, 0.0);
    for (long long j = 0; j <= std::min(m, n - 1); ++j) {
        const double* row = rowOf(j);
        for (std::size_t i = 0; i < w; ++i) run[i] += row[i];
    }
    for (long long j = 0; j < n; ++j) {
        double* dst = out.data() + static_cast<std::size_t>(j) * w;
        for (std::size_t i = 0; i < w; ++i) dst[i] = box.inner * run[i];
        if (box.end > 0.0) {
            for (const long long e : {j - m - 1, j + m + 1}) {
                if (e < 0 || e >= n) continue;
                const double* row = rowOf(e);
                for (std::size_t i = 0; i < w; ++i) dst[i] += box.end * row[i];
            }
        }
        // Slide the window: add row j + m + 1, drop row j - m.
        if (j + m + 1 < n) {
            const double* row = rowOf(j + m + 1);
            for (std::size_t i = 0; i < w; ++i) run[i] += row[i];
        }
        if (j - m >= 0) {
            const double* row = rowOf(j - m);
            for (std::size_t i = 0; i < w; ++i) run[i] -= row[i];
        }
    }
}

// Scratch memory kept per thread between rasterizations: masks are rebuilt every frame
// when weights differ, and fresh multi-megabyte buffers cost page faults each time.
struct Scratch {
    std::vector<double> cells, coverage, tmp, line, ext, prefix;

    void trim() {
        constexpr std::size_t kKeep = std::size_t{32} << 20;   // doubles (256 MiB)
        for (std::vector<double>* v : {&cells, &coverage, &tmp}) {
            if (v->capacity() > kKeep) std::vector<double>().swap(*v);
        }
    }
};

Scratch& scratch() {
    thread_local Scratch s;
    return s;
}

// Signed-area accumulation over a band of rows, W + 1 cells a row (the last one is a
// sink for the contributions right of the window). After the per-row prefix sum a cell
// holds the winding number integrated over its area.
class Accumulator {
public:
    Accumulator(int width, int rows, std::vector<double>& storage)
        : width_(width), rows_(rows), cells_(storage) {
        cells_.assign(static_cast<std::size_t>(rows) * (static_cast<std::size_t>(width) + 1), 0.0);
    }

    void clear() { std::fill(cells_.begin(), cells_.end(), 0.0); }

    const double* row(int j) const { return cells_.data() + offset(j); }

    // An edge in raster coordinates, y relative to the first stored row.
    void addEdge(double x0, double y0, double x1, double y1) {
        if (y0 == y1) return;   // horizontal edges add nothing
        double sign = 1.0;
        if (y0 > y1) {
            std::swap(x0, x1);
            std::swap(y0, y1);
            sign = -1.0;
        }
        const double dxdy = (x1 - x0) / (y1 - y0);
        const int jFirst = std::max(0, static_cast<int>(std::floor(y0)));
        const int jLast = std::min(rows_ - 1, static_cast<int>(std::ceil(y1)) - 1);
        for (int j = jFirst; j <= jLast; ++j) {
            const double rowLo = static_cast<double>(j);
            const double ya = std::max(y0, rowLo);
            const double yb = std::min(y1, rowLo + 1.0);
            if (!(yb > ya)) continue;
            const double xa = ya == y0 ? x0 : x0 + (ya - y0) * dxdy;
            const double xb = yb == y1 ? x1 : x0 + (yb - y0) * dxdy;
            addRowPiece(j, xa, xb, sign * (yb - ya));
        }
    }

private:
    std::size_t offset(int j) const {
        return static_cast<std::size_t>(j) * (static_cast<std::size_t>(width_) + 1);
    }

    // A straight piece of an edge inside row j from x = xa to x = xb, rising by dy.
    // Each cell it crosses gets dy * (area fraction right of the piece), the next cell
    // the rest, so that the prefix sum carries dy to every cell on its right. Parts left
    // of the window act as if at x = 0; parts right of it add nothing to cells < W.
    void addRowPiece(int j, double xa, double xb, double dy) {
        double* acc = cells_.data() + offset(j);
        const double w = static_cast<double>(width_);
        if (xa > xb) std::swap(xa, xb);   // dy is spread in proportion to x, sign kept
        if (std::floor(xa) == std::floor(xb) || !(xb > xa)) {
            addPoint(acc, 0.5 * (xa + xb), dy);
            return;
        }
        const double perX = dy / (xb - xa);
        if (xa < 0.0) {
            const double e = std::min(xb, 0.0);
            acc[0] += perX * (e - xa);
            xa = e;
        }
        xb = std::min(xb, w);
        if (!(xb > xa)) return;
        int c = std::min(width_ - 1, static_cast<int>(std::floor(xa)));
        double left = xa;
        while (left < xb) {
            const double right = std::min(xb, static_cast<double>(c) + 1.0);
            const double d = perX * (right - left);
            const double mid = 0.5 * (left + right) - static_cast<double>(c);
            const std::size_t ci = static_cast<std::size_t>(c);
            acc[ci] += d * (1.0 - mid);
            acc[ci + 1] += d * mid;
            left = right;
            ++c;
        }
    }

    void addPoint(double* acc, double x, double dy) const {
        if (x <= 0.0) {
            acc[0] += dy;
            return;
        }
        if (x >= static_cast<double>(width_)) return;
        const int c = std::min(width_ - 1, static_cast<int>(std::floor(x)));
        const double f = x - static_cast<double>(c);
        const std::size_t ci = static_cast<std::size_t>(c);
        acc[ci] += dy * (1.0 - f);
        acc[ci + 1] += dy * f;
    }

    int width_;
    int rows_;
    std::vector<double>& cells_;
};

// The extent of polygons on the raster and what rasterizing them takes.
struct MaskPlan {
    bool any = false;   // some polygon can enclose area
    double xMin = INFINITY, xMax = -INFINITY, yMin = INFINITY, yMax = -INFINITY;   // raster units
    Box box;
    int pad = 0;
    double rowLo = 0.0, rowHi = 0.0;   // rows that can be non-zero, [rowLo, rowHi)
    double kFirst = 0.0, kLast = 0.0;  // the copies u + k that reach columns [0, W)
    std::optional<std::string> tooLarge;
};

MaskPlan planMask(const std::vector<Polygon>& polygons, const MaskOptions& options) {
    const double wd = static_cast<double>(options.width);
    const double hd = static_cast<double>(options.height);
    MaskPlan m;
    for (const Polygon& poly : polygons) {
        if (poly.size() < 3) continue;
        for (const dvec2& p : poly) {
            if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
                throw std::invalid_argument("mask: polygon point is not finite");
            }
            m.xMin = std::min(m.xMin, p.x * wd);
            m.xMax = std::max(m.xMax, p.x * wd);
            m.yMin = std::min(m.yMin, p.y * hd);
            m.yMax = std::max(m.yMax, p.y * hd);
        }
        m.any = true;
    }
    if (!m.any) return m;
    // Feather: a tent of half-width softness * H texels = two boxes of that width.
    m.box = makeBox(options.softness * hd);
    m.pad = 2 * m.box.support;
    m.rowLo = std::floor(m.yMin) - static_cast<double>(m.pad);
    m.rowHi = std::ceil(m.yMax) + static_cast<double>(m.pad);   // exclusive
    m.kFirst = std::floor(-m.xMax / wd);
    m.kLast = std::ceil(1.0 - m.xMin / wd);
    const double rows = std::max(1.0, m.rowHi - m.rowLo);
    const double work = rows * wd * (m.kLast - m.kFirst + 1.0);
    if (!(work <= kMaxTexelWork) || !(rows * wd <= kMaxTexels) || !(m.rowLo > -1.0e9) || !(m.rowHi < 1.0e9)) {
        m.tooLarge = "the shape spans " + std::to_string(static_cast<long long>(std::ceil((m.xMax - m.xMin) / wd))) +
                     " x " + std::to_string(static_cast<long long>(std::ceil((m.yMax - m.yMin) / hd))) +
                     " canvas units, too large to rasterize at mask height " + std::to_string(options.height) +
                     " (at most " + std::to_string(static_cast<long long>(kMaxTexels)) + " texels and " +
                     std::to_string(static_cast<long long>(kMaxTexelWork)) + " texel visits per mask)";
    }
    return m;
}

}  // namespace

std::optional<std::string> checkMaskSize(const Shape& shape, const MaskOptions& options) {
    validate(options);
    const double texel = std::min(1.0 / static_cast<double>(options.width), 1.0 / static_cast<double>(options.height));
    return planMask(flattenShape(shape, options.flattenTolerance * texel), options).tooLarge;
}

MaskRaster rasterizePolygons(const std::vector<Polygon>& polygons, const MaskOptions& options) {
    validate(options);
    MaskRaster mask;
    mask.width = options.width;
    mask.height = options.height;
    const int W = options.width;
    const int H = options.height;
    const double wd = static_cast<double>(W);
    const double hd = static_cast<double>(H);

    const MaskPlan plan = planMask(polygons, options);
    if (!plan.any) return mask;
    if (plan.tooLarge) throw MaskTooLarge(*plan.tooLarge);
    const double xMin = plan.xMin, xMax = plan.xMax, yMin = plan.yMin, yMax = plan.yMax;
    const Box box = plan.box;
    const int pad = plan.pad;
    const double rowLo = plan.rowLo, rowHi = plan.rowHi, kFirst = plan.kFirst, kLast = plan.kLast;
    const int rowBegin = static_cast<int>(rowLo);
    const int rows = std::max(1, static_cast<int>(rowHi) - rowBegin);
    const std::size_t stride = static_cast<std::size_t>(W);
    const std::size_t count = static_cast<std::size_t>(rows) * stride;

    // Coverage: each copy's non-zero fill min(1, |winding|) in exact area, summed over
    // the copies (a texel is covered if any copy covers it) and clamped to 1.
    Scratch& sc = scratch();
    std::vector<double>& coverage = sc.coverage;
    coverage.assign(count, 0.0);
    Accumulator acc(W, rows, sc.cells);
    bool fresh = true;
    const double yOff = static_cast<double>(rowBegin);
    for (double k = kFirst; k <= kLast; k += 1.0) {
        const double shift = k * wd;
        if (!(xMin + shift < wd && xMax + shift > 0.0)) continue;   // misses the window
        if (!fresh) acc.clear();
        fresh = false;
        for (const Polygon& poly : polygons) {
            const std::size_t n = poly.size();
            if (n < 3) continue;
            for (std::size_t i = 0; i < n; ++i) {
                const dvec2& a = poly[i];
                const dvec2& b = poly[(i + 1) % n];
                acc.addEdge(a.x * wd + shift, a.y * hd - yOff, b.x * wd + shift, b.y * hd - yOff);
            }
        }
        for (int j = 0; j < rows; ++j) {
            const double* cells = acc.row(j);
            double* out = coverage.data() + static_cast<std::size_t>(j) * stride;
            double winding = 0.0;
            for (std::size_t i = 0; i < stride; ++i) {
                winding += cells[i];
                out[i] += std::min(1.0, std::abs(winding));
            }
        }
    }
    for (double& c : coverage) c = snap(std::min(1.0, c));

    // Feather: box, box along rows (wrapping in u), then box, box along columns.
    if (box.support > 0) {
        std::vector<double>& tmp = sc.tmp;
        tmp.resize(count);
        for (int pass = 0; pass < 2; ++pass) {
            for (int j = 0; j < rows; ++j) {
                const std::size_t o = static_cast<std::size_t>(j) * stride;
                boxPassWrapped(coverage.data() + o, tmp.data() + o, W, box, sc.ext, sc.prefix);
            }
            coverage.swap(tmp);
        }
        for (int pass = 0; pass < 2; ++pass) {
            boxPassRows(coverage, tmp, rows, W, box, sc.line);
            coverage.swap(tmp);
        }
    }

    mask.rowBegin = rowBegin;
    mask.rowCount = rows;
    mask.values.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
        mask.values[i] = static_cast<float>(snap(std::clamp(coverage[i], 0.0, 1.0)));
    }
    sc.trim();
    // Where sample() can be non-zero, conservatively: the polygons' extent grown by the
    // feather (the kernel's reach, and at least `softness`), the anti-aliased edge texel
    // and the half texel over which bilinear filtering fades it out.
    const double grow = std::max(static_cast<double>(pad), options.softness * hd) + 1.5;
    mask.uMin = (xMin - grow) / wd;
    mask.uMax = (xMax + grow) / wd;
    mask.vMin = (yMin - grow) / hd;
    mask.vMax = (yMax + grow) / hd;
    return mask;
}

MaskRaster rasterizeMask(const Shape& shape, const MaskOptions& options) {
    validate(options);
    if (!std::isfinite(options.flattenTolerance) || !(options.flattenTolerance > 0.0)) {
        throw std::invalid_argument("mask: flattenTolerance must be finite and > 0");
    }
    // Tolerance in texels -> u/v units, by the smaller texel side.
    const double texel = std::min(1.0 / static_cast<double>(options.width),
                                  1.0 / static_cast<double>(options.height));
    return rasterizePolygons(flattenShape(shape, options.flattenTolerance * texel), options);
}

}  // namespace glint
