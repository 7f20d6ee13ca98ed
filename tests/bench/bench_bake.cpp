// Bake throughput against the memset floor (issue: "Performance (a benchmark, not a
// timed test)"). Run: build/tests/bench/glint_bench --benchmark_min_time=0.5
//
//   BM_MemsetFloor/N            memset of the 6 * N * N RGBA float output buffer
//   BM_BakeFrame/N/layers/thr   one frame of a sequence: camera moves, masks cached
//   BM_BakeFrameOps/...         BM_BakeFrame with a rotate and a split on every layer
//   BM_BakeFirstFrame/...       a fresh baker: mask rasterization included
//   BM_DirectionTableCube/N     building the N x N cube's direction table (once per
//                               size and process), against BM_BakeFrame at that size
//   BM_DirectionTableDirect/N   the same table from uvFromDirection(texelDirection(...))
//                               per texel, one thread (how it was built before)
#include <cmath>
#include <cstring>
#include <vector>

#include <benchmark/benchmark.h>

#include "glint/bake/baker.hpp"
#include "glint/math/cube.hpp"
#include "glint/math/texture_space.hpp"

using namespace glint;

namespace {

// The bundled angel ring's extent (resources/presets/angel_ring.json): a band around the
// front above the equator, smooth upper edge, zigzag lower edge.
Shape angelRingLike(double uShift) {
    Outline o;
    const double u0 = 0.22 + uShift, u1 = 0.78 + uShift;
    for (int i = 0; i <= 6; ++i) {
        const double t = i / 6.0;
        o.points.push_back({{u0 + (u1 - u0) * t, 0.66 + 0.02 * std::sin(3.14159265 * t)}, 1.0, true});
    }
    for (int i = 0; i <= 20; ++i) {
        const double t = i / 20.0;
        o.points.push_back({{u1 - (u1 - u0) * t, i % 2 == 0 ? 0.615 : 0.595}, 1.0, false});
    }
    return Shape{{o}};
}

SphereSpec sphere(int layers) {
    SphereSpec s;
    s.origin = {0, 1.6, -0.05};
    for (int i = 0; i < layers; ++i) {
        LayerSpec l;
        l.shape = angelRingLike(0.07 * i);
        l.motion = {1.0, 0.1 * i, 1.0, 0.0, -0.25, 0.25};
        l.softness = 0.004;
        l.color = {1.0, 0.96, 0.88};
        s.layers.push_back(l);
    }
    return s;
}

SceneSpec sceneFor(std::int64_t frame) {
    const double a = 0.05 * static_cast<double>(frame % 120);
    SceneSpec sc;
    sc.eye = {4.0 * std::sin(a), 1.9, 4.0 * std::cos(a)};
    sc.light = Light::directional({-0.3, -0.6, -0.7});
    return sc;
}

void BM_MemsetFloor(benchmark::State& state) {
    const auto n = static_cast<std::size_t>(state.range(0));
    std::vector<float> buffer(6 * n * n * 4);
    for (auto _ : state) {
        std::memset(buffer.data(), 0, buffer.size() * sizeof(float));
        benchmark::DoNotOptimize(buffer.data());
        benchmark::ClobberMemory();
    }
    state.SetBytesProcessed(static_cast<std::int64_t>(buffer.size() * sizeof(float)) * state.iterations());
}

void BM_BakeFrame(benchmark::State& state) {
    const int n = static_cast<int>(state.range(0));
    const SphereSpec s = sphere(static_cast<int>(state.range(1)));
    Baker baker({static_cast<int>(state.range(2)), 0});
    const auto table = DirectionTable::cube(n);
    std::vector<float> out(static_cast<std::size_t>(table->pixelCount()) * 4);
    baker.bakeInto(*table, 2 * n, s, sceneFor(0), out.data());   // warm the mask cache
    std::int64_t frame = 1;
    for (auto _ : state) {
        baker.bakeInto(*table, 2 * n, s, sceneFor(frame++), out.data());
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetBytesProcessed(static_cast<std::int64_t>(out.size() * sizeof(float)) * state.iterations());
}

// BM_BakeFrame with a rotate (15 degrees) and a split (gap 0.03, vertical cut) on each
// layer, about the layer's centre (docs/operations.md): the cost of the operations' inverse
// maps per texel.
void BM_BakeFrameOps(benchmark::State& state) {
    const int n = static_cast<int>(state.range(0));
    SphereSpec s = sphere(static_cast<int>(state.range(1)));
    for (std::size_t i = 0; i < s.layers.size(); ++i) {
        LayerOp rotate;
        rotate.kind = LayerOpKind::Rotate;
        rotate.pivot = {0.5 + 0.07 * static_cast<double>(i), 0.63};
        rotate.angle = 15.0;
        LayerOp split;
        split.kind = LayerOpKind::Split;
        split.pivot = rotate.pivot;
        split.angle = 90.0;
        split.gap = 0.03;
        s.layers[i].ops = {rotate, split};
    }
    Baker baker({static_cast<int>(state.range(2)), 0});
    const auto table = DirectionTable::cube(n);
    std::vector<float> out(static_cast<std::size_t>(table->pixelCount()) * 4);
    baker.bakeInto(*table, 2 * n, s, sceneFor(0), out.data());
    std::int64_t frame = 1;
    for (auto _ : state) {
        baker.bakeInto(*table, 2 * n, s, sceneFor(frame++), out.data());
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
}

void BM_BakeFirstFrame(benchmark::State& state) {
    const int n = static_cast<int>(state.range(0));
    const SphereSpec s = sphere(static_cast<int>(state.range(1)));
    const auto table = DirectionTable::cube(n);
    std::vector<float> out(static_cast<std::size_t>(table->pixelCount()) * 4);
    for (auto _ : state) {
        Baker baker({static_cast<int>(state.range(2)), 0});
        baker.bakeInto(*table, 2 * n, s, sceneFor(3), out.data());
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
}

void BM_DirectionTableCube(benchmark::State& state) {
    const int n = static_cast<int>(state.range(0));
    for (auto _ : state) {
        const DirectionTable t = DirectionTable::buildCube(n);
        benchmark::DoNotOptimize(t.u());
    }
}

void BM_DirectionTableDirect(benchmark::State& state) {
    const int n = static_cast<int>(state.range(0));
    for (auto _ : state) {
        const auto count = static_cast<std::size_t>(6 * n * n);
        std::vector<double> u(count), v(count);
        std::size_t i = 0;
        for (int f = 0; f < kCubeFaceCount; ++f)
            for (int row = 0; row < n; ++row)
                for (int col = 0; col < n; ++col, ++i) {
                    const glm::dvec2 uv = uvFromDirection(texelDirection(static_cast<CubeFace>(f), n, col, row));
                    u[i] = wrapU(uv.x);
                    v[i] = uv.y;
                }
        const DirectionTable t(n, u, v);
        benchmark::DoNotOptimize(t.u());
    }
}

// The straightforward reference: every layer sampled at every texel, the direction and
// its (u, v) computed on the fly, one thread. For scale only.
void BM_NaiveLoop(benchmark::State& state) {
    const int n = static_cast<int>(state.range(0));
    const SphereSpec s = sphere(static_cast<int>(state.range(1)));
    std::vector<MaskRaster> masks;
    for (const LayerSpec& l : s.layers) {
        MaskOptions mo;
        mo.height = 2 * n;
        mo.width = 4 * n;
        mo.softness = l.softness;
        masks.push_back(rasterizeMask(l.shape, mo));
    }
    std::vector<float> out(6 * static_cast<std::size_t>(n) * static_cast<std::size_t>(n) * 4);
    std::int64_t frame = 1;
    for (auto _ : state) {
        const SceneSpec sc = sceneFor(frame++);
        std::vector<Offset> offsets;
        for (const LayerSpec& l : s.layers) offsets.push_back(computeOffset(l.motion, sc.eye, sc.light, s.origin));
        std::size_t i = 0;
        for (const CubeFace f : kCubeFaces)
            for (int r = 0; r < n; ++r)
                for (int c = 0; c < n; ++c, i += 4) {
                    const glm::dvec2 uv = uvFromDirection(texelDirection(f, n, c, r));
                    float a = 0.0f;
                    for (std::size_t li = 0; li < masks.size(); ++li) {
                        const float m = masks[li].sample(uv.x - offsets[li].du, uv.y - offsets[li].dv);
                        a = a + m - a * m;
                    }
                    out[i + 3] = a;
                }
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
}

void bakeArgs(benchmark::internal::Benchmark* b) {
    for (const int n : {256, 512, 1024})
        for (const int layers : {1, 4})
            for (const int threads : {1, 2}) b->Args({n, layers, threads});
    b->ArgNames({"face", "layers", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
}

}  // namespace

BENCHMARK(BM_DirectionTableCube)->Arg(256)->Arg(512)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DirectionTableDirect)->Arg(512)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MemsetFloor)->Arg(256)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BakeFrame)->Apply(bakeArgs);
BENCHMARK(BM_NaiveLoop)->Args({512, 4})->ArgNames({"face", "layers"})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BakeFrameOps)->Args({512, 4, 2})->ArgNames({"face", "layers", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BakeFirstFrame)->Args({512, 4, 2})->ArgNames({"face", "layers", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
