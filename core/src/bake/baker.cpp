#include "glint/bake/baker.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "glint/bake/layer_masks.hpp"
#include "glint/bake/layer_ops.hpp"
#include "glint/math/angles.hpp"
#include "rule/highlight_rule.hpp"

namespace glint {

// [SECTION] images

glm::vec4 RgbaImage::pixel(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4;
    return {rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]};
}

glm::vec4 CubeMapImage::texel(CubeFace f, int column, int row) const {
    const auto n = static_cast<std::size_t>(size);
    const std::size_t i = ((static_cast<std::size_t>(f) * n + static_cast<std::size_t>(row)) * n + static_cast<std::size_t>(column)) * 4;
    return {rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]};
}

RgbaImage CubeMapImage::face(CubeFace f) const {
    const auto n = static_cast<std::size_t>(size);
    RgbaImage img{size, size, {}};
    const auto first = rgba.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(f) * n * n * 4);
    img.rgba.assign(first, first + static_cast<std::ptrdiff_t>(n * n * 4));
    return img;
}

float sampleLayer(const MaskRaster& mask, bool shifted, const glm::dvec2& uv, const Offset& offset) {
    return shifted ? mask.sample(uv.x - offset.du, uv.y - offset.dv) : mask.sample(uv.x, uv.y);
}

float sampleLayer(const MaskRaster& mask, bool shifted, const glm::dvec2& uv, const Offset& offset,
                  const std::vector<ResolvedOp>& ops) {
    if (ops.empty()) return sampleLayer(mask, shifted, uv, offset);
    // As composeRun: the rule works in float, on the texel's (u, v) as the table stores it.
    glm::vec2 q(static_cast<float>(uv.x), static_cast<float>(uv.y));
    if (!inverseLookup(ops, q)) return 0.0f;
    return sampleLayer(mask, shifted, glm::dvec2(q), offset);
}

float sampleLayer(const PreparedLayer& layer, const glm::dvec2& uv) {
    return sampleLayer(*layer.mask, layer.shifted, uv, layer.offset, layer.ops);
}

// [SECTION] baker

namespace {

// One layer as the inner loop sees it.
struct LayerWork {
    const MaskRaster* mask = nullptr;
    double du = 0.0, dv = 0.0;   // sampling shift (0 when the mask was rasterized displaced)
    glm::vec3 color{0.0f};       // colour * intensity
    BlendMode blend = BlendMode::Add;
    const std::vector<ResolvedOp>* ops = nullptr;   // the layer's operations (may be empty)
};

// Calls fn(tile) for every tile of the canvas that the extent [uLo, uHi] x [vLo, vHi]
// overlaps (u unwrapped: it may lie outside [0, 1)).
template <class Fn>
void forEachTile(double uLo, double uHi, double vLo, double vHi, Fn&& fn) {
    constexpr int TU = DirectionTable::kTilesU, TV = DirectionTable::kTilesV;
    vLo = std::max(vLo, 0.0);
    vHi = std::min(vHi, 1.0);
    if (!(vHi >= vLo)) return;
    const int tv0 = std::clamp(static_cast<int>(std::floor(vLo * TV)), 0, TV - 1);
    const int tv1 = std::clamp(static_cast<int>(std::floor(vHi * TV)), 0, TV - 1);
    const bool allU = !(uHi - uLo < 1.0);
    const int tu0 = allU ? 0 : static_cast<int>(std::floor(uLo * TU));
    const int tu1 = allU ? TU - 1 : std::min(static_cast<int>(std::floor(uHi * TU)), tu0 + TU - 1);
    for (int tv = tv0; tv <= tv1; ++tv)
        for (int tu = tu0; tu <= tu1; ++tu) fn(tv * TU + ((tu % TU) + TU) % TU);
}

// The rule's blend (core/src/rule/highlight_rule.glsl blendLayer) onto one output texel.
template <int Mode>
inline void blendInto(float* o, const glm::vec3& color, float m) {
    const glm::vec4 r = rule::blendLayer(glm::vec4(o[0], o[1], o[2], o[3]), color, m, Mode);
    o[0] = r.x;
    o[1] = r.y;
    o[2] = r.z;
    o[3] = r.w;
}

// The layer composed onto the pixels [begin, end) of the table. Layers without operations
// sample their mask at the texel's (u, v) (minus the shift); layers with operations first
// take (u, v) back through them (inverseLookup), skipping texels that come from a split's
// gap. Two loops, so the common case pays nothing for the operations.
template <int Mode>
void composeRunIn(const LayerWork& w, const DirectionTable& table, std::uint32_t begin, std::uint32_t end, float* out) {
    const float* us = table.u();
    const float* vs = table.v();
    if (w.ops == nullptr || w.ops->empty()) {
        for (std::uint32_t k = begin; k < end; ++k) {
            const float m = w.mask->sample(static_cast<double>(us[k]) - w.du, static_cast<double>(vs[k]) - w.dv);
            if (!(m > 0.0f)) continue;
            blendInto<Mode>(out + static_cast<std::size_t>(k) * 4, w.color, m);
        }
        return;
    }
    const std::vector<ResolvedOp>& ops = *w.ops;
    for (std::uint32_t k = begin; k < end; ++k) {
        glm::vec2 q(us[k], vs[k]);
        if (!inverseLookup(ops, q)) continue;
        const float m = w.mask->sample(static_cast<double>(q.x) - w.du, static_cast<double>(q.y) - w.dv);
        if (!(m > 0.0f)) continue;
        blendInto<Mode>(out + static_cast<std::size_t>(k) * 4, w.color, m);
    }
}

void composeRun(const LayerWork& w, const DirectionTable& table, std::uint32_t begin, std::uint32_t end, float* out) {
    switch (w.blend) {
        case BlendMode::Add: composeRunIn<rule::BLEND_ADD>(w, table, begin, end, out); break;
        case BlendMode::Screen: composeRunIn<rule::BLEND_SCREEN>(w, table, begin, end, out); break;
        case BlendMode::Over: composeRunIn<rule::BLEND_OVER>(w, table, begin, end, out); break;
    }
}

}  // namespace

struct Baker::Impl {
    BakeOptions options;
    LayerMaskCache masks;
    // Per layer, a bitmap of the chunks its shifted mask can reach; reused between frames.
    std::vector<std::vector<std::uint64_t>> chunkBits;
    std::vector<std::uint32_t> visit;   // chunks any layer reaches, ascending
};

Baker::Baker(BakeOptions options) : impl_(std::make_unique<Impl>()) {
    if (options.threads < 0) throw std::invalid_argument("thread count must be >= 0");
    if (options.maskHeight < 0) throw std::invalid_argument("mask height must be >= 0");
    impl_->options = options;
}

Baker::~Baker() = default;

int Baker::threadCount() const {
    if (impl_->options.threads > 0) return impl_->options.threads;
    return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

void Baker::bakeInto(const DirectionTable& table, int maskHeight, const SphereSpec& sphere,
                     const SceneSpec& scene, float* out) {
    std::memset(out, 0, static_cast<std::size_t>(table.pixelCount()) * 4 * sizeof(float));

    const std::vector<PreparedLayer> prepared = impl_->masks.prepare(sphere, scene, maskHeight);
    std::vector<LayerWork> work;
    for (const PreparedLayer& p : prepared) {
        LayerWork w;
        w.mask = p.mask;
        if (p.shifted) {
            w.du = p.offset.du;
            w.dv = p.offset.dv;
        }
        w.color = glm::vec3(p.color);
        w.blend = p.blend;
        w.ops = &p.ops;   // `prepared` outlives the loops below
        work.push_back(w);
    }
    if (work.empty()) return;

    // Which chunks each layer reaches: the chunks of the tiles its extent overlaps, with
    // one mask texel of margin (bilinear sampling reaches that far past the extent); for a
    // layer with operations, the tiles of that extent's image through them. forwardBox
    // gives a conservative rectangle, so the extent goes through in cells about a tile in
    // size: the rectangle around a whole rotated band is mostly empty, the rectangles
    // around its small pieces are not (docs/PERFORMANCE.md, "Operations").
    const std::size_t words = (static_cast<std::size_t>(table.chunkCount()) + 63) / 64;
    impl_->chunkBits.resize(work.size());
    for (std::size_t li = 0; li < work.size(); ++li) {
        const LayerWork& w = work[li];
        std::vector<std::uint64_t>& bits = impl_->chunkBits[li];
        bits.assign(words, 0);
        const double mu = 1.0 / w.mask->width, mv = 1.0 / w.mask->height;
        UvBox box{w.mask->uMin + w.du - mu, w.mask->uMax + w.du + mu, w.mask->vMin + w.dv - mv, w.mask->vMax + w.dv + mv};
        const auto mark = [&](const UvBox& b) {
            forEachTile(b.uMin, b.uMax, b.vMin, b.vMax, [&](int tile) {
                for (const std::uint32_t c : table.chunksInTile(tile)) bits[c >> 6] |= std::uint64_t{1} << (c & 63);
            });
        };
        if (w.ops->empty()) {
            mark(box);
            continue;
        }
        constexpr int TU = DirectionTable::kTilesU, TV = DirectionTable::kTilesV;
        const double su = std::min(box.uMax - box.uMin, 1.0), sv = box.vMax - box.vMin;
        const int nu = std::clamp(static_cast<int>(std::ceil(su * TU)), 1, TU);
        const int nv = std::clamp(static_cast<int>(std::ceil(sv * TV)), 1, TV);
        for (int iv = 0; iv < nv; ++iv) {
            for (int iu = 0; iu < nu; ++iu) {
                const UvBox cell{box.uMin + su * iu / nu, box.uMin + su * (iu + 1) / nu, box.vMin + sv * iv / nv,
                                 box.vMin + sv * (iv + 1) / nv};
                mark(forwardBox(*w.ops, cell));
            }
        }
    }
    std::vector<std::uint32_t>& visit = impl_->visit;
    visit.clear();
    for (std::size_t wi = 0; wi < words; ++wi) {
        std::uint64_t any = 0;
        for (std::size_t li = 0; li < work.size(); ++li) any |= impl_->chunkBits[li][wi];
        while (any) {
            const int bit = std::countr_zero(any);
            visit.push_back(static_cast<std::uint32_t>(wi * 64 + static_cast<std::size_t>(bit)));
            any &= any - 1;
        }
    }

    // Chunks are handed out in blocks, in memory order; each pixel belongs to one chunk,
    // and its layers are composed in order, so the thread count can't change the result.
    constexpr std::size_t kBlock = 16;
    const std::size_t blocks = (visit.size() + kBlock - 1) / kBlock;
    std::atomic<std::size_t> next{0};
    const auto worker = [&] {
        for (;;) {
            const std::size_t blk = next.fetch_add(1, std::memory_order_relaxed);
            if (blk >= blocks) return;
            const std::size_t end = std::min(visit.size(), (blk + 1) * kBlock);
            for (std::size_t i = blk * kBlock; i < end; ++i) {
                const std::uint32_t c = visit[i];
                const std::uint32_t b = table.chunkBegin(static_cast<int>(c)), e = table.chunkBegin(static_cast<int>(c) + 1);
                for (std::size_t li = 0; li < work.size(); ++li)
                    if ((impl_->chunkBits[li][c >> 6] >> (c & 63)) & 1u) composeRun(work[li], table, b, e, out);
            }
        }
    };
    const int threads = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(std::min(threadCount(), 64)), blocks));
    if (threads <= 1) {
        worker();
        return;
    }
    std::vector<std::jthread> pool;
    pool.reserve(static_cast<std::size_t>(threads - 1));
    for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
    worker();
}

CubeMapImage Baker::bakeCube(const SphereSpec& sphere, const SceneSpec& scene, int faceSize) {
    const auto table = DirectionTable::cube(faceSize);
    CubeMapImage img;
    img.size = faceSize;
    img.rgba.resize(static_cast<std::size_t>(table->pixelCount()) * 4);
    const int mh = impl_->options.maskHeight > 0 ? impl_->options.maskHeight : 2 * faceSize;
    bakeInto(*table, mh, sphere, scene, img.rgba.data());
    return img;
}

RgbaImage Baker::bakeLatLong(const SphereSpec& sphere, const SceneSpec& scene, int width, int height) {
    const auto table = DirectionTable::latLong(width, height);
    RgbaImage img{width, height, {}};
    img.rgba.resize(static_cast<std::size_t>(table->pixelCount()) * 4);
    const int mh = impl_->options.maskHeight > 0 ? impl_->options.maskHeight : height;
    bakeInto(*table, mh, sphere, scene, img.rgba.data());
    return img;
}

}  // namespace glint
