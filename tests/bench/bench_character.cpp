// Characters (issue: characters that move, "Performance"; docs/characters.md):
//
//   BM_CharacterFrame/rigid     one frame of the tests' character (50k triangles) drawn from
//                               its CPU-deformed mesh, no skinning in the vertex stage
//   BM_CharacterFrame/skinned   the same frame skinned on the GPU (8 influences on the
//                               hair, morph targets on the face), joint matrices uploaded
//   BM_CharacterLoad/glint      loadCharacter on the character's GLB: the checks of
//                               docs/security.md (the glTF pre-scan with the skin values),
//                               Assimp, and the character built from Assimp's scene
//   BM_CharacterLoad/assimp     Assimp alone importing the same file with the same flags
//
// The ratios skinned / rigid (target <= 1.15) and glint / assimp (target <= 1.5) are
// reported in docs/PERFORMANCE.md. Run:
//   build/tests/bench/glint_bench --benchmark_filter=Character --benchmark_min_time=1
#include <filesystem>
#include <memory>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <benchmark/benchmark.h>

#include "../unit/character_fixture.hpp"
#include "glint/graph/character_rig.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/preset.hpp"
#include "glint/io/character.hpp"
#include "glint/render/headless.hpp"
#include "glint/render/renderer.hpp"

using namespace glint;

namespace {

#ifndef GLINT_BENCH_W
#define GLINT_BENCH_W 1280
#define GLINT_BENCH_H 720
#endif

// The tests' character at 2 x 100 x 125 triangles for the face and the hair: 50,012.
struct CharacterScene {
    std::filesystem::path dir = std::filesystem::temp_directory_path() / "glint-bench-character";
    std::filesystem::path glb;
    std::shared_ptr<const Character> character;
    std::shared_ptr<const CharacterRig> rig;
    render::FrameInputs inputs;

    CharacterScene() {
        test::TestCharacterOptions o;
        o.sphereRings = 100;
        o.sphereSegments = 125;
        glb = test::writeTestCharacter(dir, "kit50k", o);
        character = std::make_shared<const Character>(loadCharacter(glb));
        const Document doc = presetFromJson(test::testCharacterPreset("kit50k.glb", 1.0, R"({"head": "Head"})"), "kit.json");
        rig = std::make_shared<const CharacterRig>(character, rigOptions(doc, {}), characterClock(*character, doc, std::nullopt));
        EvalContext ctx;
        ctx.defaultOrigin = rig->defaultOrigin();
        ctx.modelFrame = rig;
        ctx.frame = 9.0;
        const Evaluated e = evaluate(doc, ctx);
        inputs = render::frameInputs(e, 14.0);   // the head and hair fill the frame
        inputs.deformation = rig->deformationAt(9.0, e.sceneState.model);
    }
};

CharacterScene& characterScene() {
    static CharacterScene s;
    return s;
}

render::HeadlessContext& context() {
    static render::HeadlessContext c;
    return c;
}

void BM_CharacterFrame(benchmark::State& state) {
    context();
    CharacterScene& sc = characterScene();
    const bool skinned = state.range(0) == 1;
    render::Renderer renderer;
    render::FrameInputs in = sc.inputs;
    if (skinned) {
        renderer.setMesh(sc.character->mesh, &sc.character->skin);
    } else {
        renderer.setMesh(deformMesh(sc.character->mesh, sc.character->skin, in.deformation));
        in.deformation = {};
    }
    render::OffscreenTarget target(GLINT_BENCH_W, GLINT_BENCH_H);
    render::RenderSettings s;
    s.samples = 1;
    s.lookup = render::HighlightLookup::Direct;
    s.highlightSubMeshes = sc.rig->hair();
    renderer.render(in, s, target.target());   // masks made once
    render::finishGpuWork();
    for (auto _ : state) {
        renderer.render(in, s, target.target());
        render::finishGpuWork();
    }
    state.SetLabel(skinned ? "skinned" : "rigid");
}

void BM_CharacterLoad(benchmark::State& state) {
    CharacterScene& sc = characterScene();
    const bool glint = state.range(0) == 0;
    for (auto _ : state) {
        if (glint) {
            benchmark::DoNotOptimize(loadCharacter(sc.glb));
        } else {
            Assimp::Importer importer;
            importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
            const aiScene* scene = importer.ReadFile(sc.glb.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                                          aiProcess_SortByPType | aiProcess_ValidateDataStructure);
            benchmark::DoNotOptimize(scene);
        }
    }
    state.SetLabel(glint ? "glint" : "assimp");
}

}  // namespace

BENCHMARK(BM_CharacterFrame)->Arg(0)->Arg(1)->ArgName("skinned")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CharacterLoad)->Arg(0)->Arg(1)->ArgName("reader")->Unit(benchmark::kMillisecond)->UseRealTime();
