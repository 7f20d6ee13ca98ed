// Frame times of the renderer on one mesh and resolution (issue: renderer, "Performance"),
// on whatever GL the headless EGL context gets (Mesa llvmpipe on machines without a GPU):
//
//   BM_Frame/plain_toon        the toon shader alone
//   BM_Frame/matcap            toon + a matcap lookup (how popular toon shaders draw hair highlights)
//   BM_Frame/glint_direct      toon + Glint's highlight looked up directly in the shifted masks
//   BM_Frame/glint_cube        toon + Glint's highlight from the cube map (map unchanged)
//   BM_FrameMovingCamera       cube map rebuilt every frame (the camera moves) + model pass
//   BM_CubeRebuild/N/layers    step II alone at N x N faces
//   BM_DirectOverMatcap        matcap and direct frames in turns, frame by frame: the
//                              direct lookup's cost against the matcap's, both timed
//                              under the same load (counter direct_over_matcap)
//   BM_FirstDirectFrame/layers a direct frame of a layer count the renderer has not drawn
//                              yet: its programs compiled (once a count), then the frame
//
// Each iteration waits for the GL to finish (glFinish). Run:
//   build/tests/bench/glint_bench --benchmark_filter='Frame|Cube' --benchmark_min_time=1
#include <algorithm>
#include <chrono>
#include <ctime>
#include <memory>

#include <benchmark/benchmark.h>

#include "glint/graph/evaluate.hpp"
#include "glint/graph/preset.hpp"
#include "glint/io/mesh.hpp"
#include "glint/render/headless.hpp"
#include "glint/render/renderer.hpp"

using namespace glint;

namespace {

// 1280x720, no MSAA (llvmpipe's multisampling multiplies the fragment work; on a GPU
// build with -DGLINT_BENCH_SAMPLES=4 to measure the shipped default).
#ifndef GLINT_BENCH_W
#define GLINT_BENCH_W 1280
#define GLINT_BENCH_H 720
#endif
#ifndef GLINT_BENCH_SAMPLES
#define GLINT_BENCH_SAMPLES 1
#endif
constexpr int kWidth = GLINT_BENCH_W, kHeight = GLINT_BENCH_H;
constexpr int kSamples = GLINT_BENCH_SAMPLES;

struct Scene {
    render::HeadlessContext context;
    std::unique_ptr<render::Renderer> renderer;
    std::unique_ptr<render::OffscreenTarget> target;
    render::FrameInputs inputs;
    MeshData mesh;   // the bundled hair, for benchmarks that need a renderer of their own

    Scene() {
        const std::filesystem::path preset = std::filesystem::path(GLINT_RESOURCE_DIR) / "angel_ring.json";
        const Document doc = loadPreset(preset);
        mesh = loadMesh(resolveMeshPath(doc, preset));
        EvalContext ctx;
        ctx.defaultOrigin = boundingBox(mesh).centre();
        inputs = render::frameInputs(evaluate(doc, ctx));
        renderer = std::make_unique<render::Renderer>();
        renderer->setMesh(mesh);
        target = std::make_unique<render::OffscreenTarget>(kWidth, kHeight);
    }
};

// CPU seconds of every thread of this process so far.
double processCpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

Scene& scene() {
    static Scene s;
    return s;
}

// The angel ring's layer repeated, each a little further round, so layers don't overlap exactly.
SphereSpec withLayers(const SphereSpec& base, int layers) {
    SphereSpec s = base;
    s.layers.clear();
    for (int i = 0; i < layers; ++i) {
        LayerSpec l = base.layers.front();
        for (Outline& o : l.shape.outlines)
            for (ControlPoint& p : o.points) p.uv.x += 0.05 * i;
        s.layers.push_back(l);
    }
    return s;
}

render::RenderSettings settingsFor(int variant) {
    render::RenderSettings s;
    s.cubeSize = 512;
    s.samples = kSamples;
    s.outline = false;   // the baselines have none either
    if (variant == 0) s.shading = render::ShadingModel::PlainToon;
    if (variant == 1) s.shading = render::ShadingModel::Matcap;
    if (variant == 2) s.lookup = render::HighlightLookup::Direct;
    return s;
}

void BM_Frame(benchmark::State& state) {
    Scene& sc = scene();
    const render::RenderSettings s = settingsFor(static_cast<int>(state.range(0)));
    sc.renderer->render(sc.inputs, s, sc.target->target());   // masks and cube map made once
    render::finishGpuWork();
    const double cpu0 = processCpuSeconds();
    for (auto _ : state) {
        sc.renderer->render(sc.inputs, s, sc.target->target());
        render::finishGpuWork();
    }
    // The CPU time of the whole process (llvmpipe's rasterizer threads too) a frame: on a
    // shared machine the work, less moved by the other processes than the wall clock.
    state.counters["process_cpu_ms"] = benchmark::Counter(
        1000.0 * (processCpuSeconds() - cpu0) / static_cast<double>(std::max<benchmark::IterationCount>(state.iterations(), 1)));
    static const char* names[] = {"plain_toon", "matcap", "glint_direct", "glint_cube"};
    state.SetLabel(names[state.range(0)]);
}

void BM_FrameMovingCamera(benchmark::State& state) {
    Scene& sc = scene();
    render::FrameInputs in = sc.inputs;
    in.sphere = withLayers(sc.inputs.sphere, static_cast<int>(state.range(0)));
    const render::RenderSettings s = settingsFor(3);
    double t = 0.0;
    for (auto _ : state) {
        t += 0.01;
        in.scene.eye = sc.inputs.scene.eye + glm::dvec3(std::sin(t), 0.0, 0.0);
        sc.renderer->render(in, s, sc.target->target());
        render::finishGpuWork();
    }
}

// The measure (docs/PERFORMANCE.md, "The lookup compiled for the frame"): the direct
// frame's time over the matcap frame's. On a shared machine whole benchmarks a second apart
// see different loads (±30 %); frames in turns share it.
void BM_DirectOverMatcap(benchmark::State& state) {
    Scene& sc = scene();
    const render::RenderSettings matcap = settingsFor(1), direct = settingsFor(2);
    for (const render::RenderSettings& s : {matcap, direct}) {   // programs, masks and cube map made once
        sc.renderer->render(sc.inputs, s, sc.target->target());
        render::finishGpuWork();
    }
    using clock = std::chrono::steady_clock;
    double matcapSeconds = 0.0, directSeconds = 0.0;
    for (auto _ : state) {
        const auto t0 = clock::now();
        sc.renderer->render(sc.inputs, matcap, sc.target->target());
        render::finishGpuWork();
        const auto t1 = clock::now();
        sc.renderer->render(sc.inputs, direct, sc.target->target());
        render::finishGpuWork();
        const auto t2 = clock::now();
        matcapSeconds += std::chrono::duration<double>(t1 - t0).count();
        directSeconds += std::chrono::duration<double>(t2 - t1).count();
    }
    const double n = static_cast<double>(std::max<benchmark::IterationCount>(state.iterations(), 1));
    state.counters["matcap_ms"] = 1000.0 * matcapSeconds / n;
    state.counters["direct_ms"] = 1000.0 * directSeconds / n;
    state.counters["direct_over_matcap"] = matcapSeconds > 0.0 ? directSeconds / matcapSeconds : 0.0;
}

// The direct lookup's program is compiled for the frame's layer count (the layers
// unrolled: renderer.cpp, modelProgramFor), so the first frame after an edit that adds or
// removes a layer compiles one; a fresh renderer each iteration measures that frame.
void BM_FirstDirectFrame(benchmark::State& state) {
    Scene& sc = scene();
    render::FrameInputs in = sc.inputs;
    in.sphere = withLayers(sc.inputs.sphere, static_cast<int>(state.range(0)));
    const render::RenderSettings s = settingsFor(2);
    for (auto _ : state) {
        state.PauseTiming();
        auto renderer = std::make_unique<render::Renderer>();
        renderer->setMesh(sc.mesh);
        render::finishGpuWork();
        state.ResumeTiming();
        renderer->render(in, s, sc.target->target());
        render::finishGpuWork();
    }
}

void BM_CubeRebuild(benchmark::State& state) {
    Scene& sc = scene();
    const SphereSpec sphere = withLayers(sc.inputs.sphere, static_cast<int>(state.range(1)));
    const int n = static_cast<int>(state.range(0));
    sc.renderer->rebuildCubeMap(sphere, sc.inputs.scene, n);   // masks rasterized once
    for (auto _ : state) {
        sc.renderer->rebuildCubeMap(sphere, sc.inputs.scene, n);
        render::finishGpuWork();
    }
}

}  // namespace

BENCHMARK(BM_Frame)->DenseRange(0, 3)->ArgName("shading")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FrameMovingCamera)->Arg(1)->Arg(4)->ArgName("layers")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DirectOverMatcap)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FirstDirectFrame)->Arg(1)->Arg(4)->ArgName("layers")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);
BENCHMARK(BM_CubeRebuild)->Args({512, 1})->Args({512, 4})->ArgNames({"face", "layers"})->Unit(benchmark::kMillisecond)->UseRealTime();
