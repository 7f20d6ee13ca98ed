// The engine templates (core/src/export/templates/, docs/architecture.md "Engine
// templates") checked by their languages' own tools, as files and as glint export writes
// them into packages: Python by py_compile, the three.js modules by node --check, GDScript
// by Godot's own parser (godot3 --check-only), the shaders by glslangValidator. What they
// draw is held by the real clients' tests (test_godot.cpp, test_blender.cpp,
// test_three.cpp, test_engines.cpp). Label engines.
#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "engine_test_support.hpp"

namespace fs = std::filesystem;

namespace glint {
namespace {

using namespace engines_test;

const fs::path kTemplates = GLINT_TEMPLATE_DIR;

std::vector<fs::path> templatesEndingIn(const std::string& ext) {
    std::vector<fs::path> out;
    for (const auto& e : fs::recursive_directory_iterator(kTemplates))
        if (e.is_regular_file() && e.path().extension() == ext) out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

// Python's compiler on `file`, the byte code written into `work` (never next to the file).
void expectPythonCompiles(const fs::path& file, const fs::path& work) {
    const fs::path log = work / (file.stem().string() + ".py.log");
    const int rc = run("python3 -c 'import py_compile, sys; py_compile.compile(sys.argv[1], cfile=sys.argv[2], doraise=True)' '" +
                           file.string() + "' '" + (work / (file.stem().string() + ".pyc")).string() + "'",
                       log);
    EXPECT_EQ(rc, 0) << file << " does not compile as Python:\n" << readText(log);
}

// node --check on `file` as an ES module (copied to .mjs when it is not one).
void expectModuleParses(const fs::path& file, const fs::path& work) {
    fs::path mjs = file;
    if (file.extension() != ".mjs") {
        mjs = work / (file.stem().string() + ".mjs");
        fs::copy_file(file, mjs, fs::copy_options::overwrite_existing);
    }
    const fs::path log = work / (file.filename().string() + ".node.log");
    EXPECT_EQ(run("node --check '" + mjs.string() + "'", log), 0) << file << " does not parse as an ES module:\n" << readText(log);
}

// three.js 0.170's shader chunk `name` (src/renderers/shaders/ShaderChunk/NAME.glsl.js,
// tests/engines/web): the GLSL in its template literal.
std::string threeChunk(const std::string& name) {
    const fs::path file = fs::path(GLINT_ENGINE_SOURCE_DIR) / "web" / "node_modules" / "three" / "src" / "renderers" / "shaders" /
                          "ShaderChunk" / (name + ".glsl.js");
    const std::string js = readText(file);
    const std::size_t a = js.find('`'), b = js.rfind('`');
    EXPECT_TRUE(a != std::string::npos && b > a) << file << ": no shader chunk there (npm ci in tests/engines/web)";
    return a != std::string::npos && b > a ? js.substr(a + 1, b - a - 1) : std::string();
}

// `#include <chunk>` lines replaced by three.js's chunks, as three.js resolves them.
std::string resolveThreeIncludes(const std::string& text) {
    std::istringstream in(text);
    std::ostringstream out;
    std::string line;
    const std::string tag = "#include <";
    while (std::getline(in, line)) {
        const std::size_t at = line.find(tag), end = line.find('>', at == std::string::npos ? 0 : at);
        if (at != std::string::npos && end != std::string::npos && line.find_first_not_of(" \t") == at)
            out << threeChunk(line.substr(at + tag.size(), end - at - tag.size())) << '\n';
        else
            out << line << '\n';
    }
    return out.str();
}

// The module's shaders (its template literals) as GLSL ES 3.00 through glslang, with the
// declarations three.js puts in front of a ShaderMaterial's shaders stood in for and its
// chunks (#include <...>) resolved; the vertex stage also as three.js compiles it for a
// SkinnedMesh with morph targets (USE_SKINNING, USE_MORPHTARGETS, USE_MORPHNORMALS), and
// as GlintHighlightMaterial's defines make it (GLINT_DIRECT: it hands on the layers' shifts).
void expectThreeShadersCompile(const fs::path& module, const fs::path& work) {
    const std::string js = readText(module);
    const std::string vertexPrefix = "#version 300 es\nuniform mat4 projectionMatrix;\nuniform mat4 modelViewMatrix;\n"
                                     "in vec3 position;\nin vec3 normal;\n";
    const std::string skinnedPrefix = vertexPrefix +
                                      "precision highp sampler2DArray;\n#define USE_SKINNING\n#define USE_MORPHTARGETS\n#define USE_MORPHNORMALS\n"
                                      "#define MORPHTARGETS_COUNT 2\n#define MORPHTARGETS_TEXTURE_STRIDE 2\n"
                                      "in vec4 skinIndex;\nin vec4 skinWeight;\n";
    const std::string fragmentPrefix = "#version 300 es\nprecision highp float;\nvec4 linearToOutputTexel(vec4 c) { return c; }\n";
    int stages = 0;
    for (std::size_t at = js.find("export const glint"); at != std::string::npos; at = js.find("export const glint", at + 1)) {
        const std::size_t name = at + std::string("export const ").size(), eq = js.find(" = `", at);
        if (eq == std::string::npos || js.find('\n', at) < eq) continue;
        const std::string shader = js.substr(name, eq - name);
        std::string text;
        std::size_t i = eq + 4;
        for (; i < js.size() && js[i] != '`'; ++i) {
            if (js[i] == '\\' && i + 1 < js.size()) ++i;   // jsTemplate's escapes
            text += js[i];
        }
        const bool vertex = shader.find("Vertex") != std::string::npos;
        std::vector<std::pair<std::string, std::string>> variants = {{"", vertex ? vertexPrefix : fragmentPrefix}};
        if (vertex) {
            variants.emplace_back("_skinned", skinnedPrefix);
            variants.emplace_back("_direct", vertexPrefix + "#define GLINT_DIRECT 1\n");
        }
        for (const auto& [suffix, prefix] : variants) {
            const fs::path file = work / (module.stem().string() + "_" + shader + suffix + (vertex ? ".vert" : ".frag"));
            writeText(file, prefix + resolveThreeIncludes(text));
            const fs::path log = work / (file.filename().string() + ".log");
            EXPECT_EQ(run("glslangValidator '" + file.string() + "'", log), 0) << shader << suffix << " of " << module
                                                                              << " does not compile:\n" << readText(log);
        }
        ++stages;
    }
    EXPECT_GE(stages, 2) << module << ": no vertex and fragment shader found";
}

TEST(EngineTemplates, PythonAndJavaScriptTemplatesPassTheirTools) {
    requireTool("python3");
    requireTool("node");
    const fs::path work = scratch("templates_tools");
    fs::create_directories(work);
    const std::vector<fs::path> python = templatesEndingIn(".py"), modules = templatesEndingIn(".mjs");
    ASSERT_FALSE(python.empty());
    ASSERT_FALSE(modules.empty());
    for (const fs::path& f : python) expectPythonCompiles(f, work);
    for (const fs::path& f : modules) expectModuleParses(f, work);

    // A broken one fails: the checks see what they are given.
    writeText(work / "broken.py", "def f(:\n    pass\n");
    const int py = run("python3 -c 'import py_compile, sys; py_compile.compile(sys.argv[1], cfile=sys.argv[2], doraise=True)' '" +
                           (work / "broken.py").string() + "' '" + (work / "broken.pyc").string() + "'",
                       work / "broken.py.log");
    EXPECT_NE(py, 0);
    writeText(work / "broken.mjs", "export const x = ;\n");
    EXPECT_NE(run("node --check '" + (work / "broken.mjs").string() + "'", work / "broken.node.log"), 0);
}

// One Godot start loads every script (tests/engines/godot/check_scripts.gd): Godot's
// GDScript parser and compiler, as --check-only runs them, and a broken script fails.
TEST(EngineTemplates, GodotScriptsParseInGodot) {
    requireTool("godot3");
    requireTool("xvfb-run");
    const fs::path project = scratch("templates_godot");
    fs::create_directories(project);
    writeText(project / "project.godot", "config_version=4\n");
    fs::copy_file(fs::path(GLINT_ENGINE_SOURCE_DIR) / "godot" / "check_scripts.gd", project / "check_scripts.gd");
    std::string args;
    std::vector<std::string> scripts;
    for (const fs::path& f : templatesEndingIn(".gd")) {
        fs::copy_file(f, project / f.filename());
        scripts.push_back("res://" + f.filename().string());
        args += " '" + scripts.back() + "'";
    }
    // glint_demo.gd, glint_frames.gd, glint_highlight.gd, glint_obj.gd, plugin.gd
    ASSERT_EQ(scripts.size(), 5u);
    writeText(project / "broken.gd", "extends Reference\nfunc f():\n\tvar x = = 1\n");
    const fs::path log = project / "check.log";
    // Godot's own exit status, written into the log: xvfb-run's is sometimes 5 after Godot
    // finished ("problem while cleaning up temporary directory", seen once in CI).
    const int rc = run("xvfb-run -a sh -c \"godot3 --no-window --path '" + project.string() + "' -s res://check_scripts.gd --" +
                           args + " res://broken.gd; echo GODOT_EXIT=\\$?\"",
                       log);
    const std::string out = readText(log);
    EXPECT_TRUE(rc == 0 || rc == 5) << "xvfb-run: " << rc << "\n" << out;
    EXPECT_NE(out.find("GODOT_EXIT=1\n"), std::string::npos) << out;   // broken.gd
    for (const std::string& s : scripts) EXPECT_NE(out.find("PARSED " + s + "\n"), std::string::npos) << s << ":\n" << out;
    EXPECT_NE(out.find("FAILED res://broken.gd"), std::string::npos) << out;
}

// The files glint export writes from the templates, for every target and both modes.
TEST(EngineTemplates, ExportedPackagesPassTheirTools) {
    requireTool("python3");
    requireTool("node");
    requireTool("glslangValidator");
    const fs::path dir = scratch("templates_packages");
    const fs::path preset = prepareShots(dir);
    for (const char* mode : {"direct", "baked"}) {
        const std::string m = mode;
        const fs::path work = dir / m;
        fs::create_directories(work);
        const fs::path blender = exportShots(preset, "blender", work / "blender", "--mode " + m + " --mask-size 64 --cube-size 16");
        expectPythonCompiles(blender / "glint_blender.py", work);
        const fs::path three = exportShots(preset, "three", work / "three", "--mode " + m + " --mask-size 64 --cube-size 16");
        expectModuleParses(three / "glint_highlight.js", work);
        expectThreeShadersCompile(three / "glint_highlight.js", work);
        const fs::path glsl = exportShots(preset, "glsl", work / "glsl", "--mode " + m + " --mask-size 64 --cube-size 16");
        // The include as a GLSL 4.10 fragment shader of its own (glslang's GLSL front end).
        const std::string call = m == "baked" ? "glintBakedShade(vec3(0.0, 1.5, 0.5), vec3(0.0, 0.0, 1.0), vec4(0.0, -1.0, -1.0, 0.0))"
                                              : "glintShade(vec3(0.0, 1.5, 0.5), vec3(0.0, 0.0, 1.0), vec3(0.0, 1.5, 4.0), "
                                                "vec4(0.0, -1.0, -1.0, 0.0))";
        writeText(work / "glsl.frag", "#version 410 core\n" + readText(glsl / "glint_highlight.glsl") +
                                          "out vec4 color;\nvoid main() { color = vec4(" + call + ", 1.0); }\n");
        EXPECT_EQ(run("glslangValidator '" + (work / "glsl.frag").string() + "'", work / "glsl.log"), 0)
            << "the exported GLSL does not compile:\n" << readText(work / "glsl.log");
        const fs::path hlsl = exportShots(preset, "hlsl", work / "hlsl", "--mode " + m + " --mask-size 64 --cube-size 16");
        std::string hcall = call;
        for (const auto& [from, to] : {std::pair<std::string, std::string>{"vec3(", "float3("}, {"vec4(", "float4("}}) {
            for (std::size_t at = hcall.find(from); at != std::string::npos; at = hcall.find(from, at + to.size()))
                hcall.replace(at, from.size(), to);
        }
        writeText(work / "hlsl.hlsl", readText(hlsl / "glint_highlight.hlsl") +
                                          "float4 main() : SV_Target { return float4(" + hcall + ", 1.0); }\n");
        EXPECT_EQ(run("glslangValidator -D -V -S frag -e main -o '" + (work / "hlsl.spv").string() + "' '" +
                          (work / "hlsl.hlsl").string() + "'",
                      work / "hlsl.log"),
                  0)
            << "the exported HLSL does not compile:\n" << readText(work / "hlsl.log");
    }
}

// ---- The engine pages as a new user follows them --------------------------------------

// The shell commands of a page's code blocks, continuation lines joined, comments dropped.
std::vector<std::string> pageCommands(const std::string& page) {
    std::vector<std::string> out;
    std::istringstream in(page);
    bool fence = false, block = false;   // inside a fence; inside one of shell commands
    std::string pending;
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("```", 0) == 0) {
            const std::string lang = line.substr(3);
            fence = !fence;
            block = fence && (lang.empty() || lang == "sh");
            continue;
        }
        if (!block) continue;
        if (const std::size_t hash = line.find("  #"); hash != std::string::npos) line.erase(hash);
        if (line.rfind("#", 0) == 0) continue;
        while (!line.empty() && line.back() == ' ') line.pop_back();
        if (!line.empty() && line.back() == '\\') {
            pending += line.substr(0, line.size() - 1);
            continue;
        }
        pending += line;
        std::size_t start = pending.find_first_not_of(' ');
        if (start != std::string::npos) out.push_back(pending.substr(start));
        pending.clear();
    }
    return out;
}

std::vector<std::string> words(const std::string& command) {
    std::vector<std::string> w;
    std::istringstream in(command);
    for (std::string x; in >> x;) {
        if (x.size() >= 2 && (x.front() == '\'' || x.front() == '"') && x.back() == x.front()) x = x.substr(1, x.size() - 2);
        w.push_back(x);
    }
    return w;
}

// What a page's commands get wrong for a user in a fresh clone who has built it
// (`bash scripts/build.sh build`) and runs them from the repository root, as the pages say:
// each `glint export` is run (its --out into `work`) and must succeed; the files the other
// commands name (build/..., tests/..., resources/...) must be there; a `glint render` that a
// page compares with the package it exported must sample the package's mask height
// (direct: --cube-size = --mask-size / 2) or its cube size (--lookup cube).
std::vector<std::string> pageProblems(const std::string& name, const std::string& page, const fs::path& work) {
    const fs::path source = fs::path(GLINT_ENGINE_SOURCE_DIR).parent_path().parent_path();
    const fs::path build = fs::path(GLINT_CLI_PATH).parent_path().parent_path();
    std::vector<std::string> problems;
    int maskSize = 256, cubeSize = 256, n = 0;
    for (const std::string& command : pageCommands(page)) {
        const std::vector<std::string> w = words(command);
        if (w.empty()) continue;
        for (const std::string& x : w) {
            for (const char* root : {"build/", "tests/", "resources/", "scripts/"})
                if (x.rfind(root, 0) == 0 && x.find('#') == std::string::npos && x.find('*') == std::string::npos) {
                    const fs::path at = x.rfind("build/", 0) == 0 ? build / x.substr(6) : source / x;
                    if (!fs::exists(at)) problems.push_back(name + ": `" + command + "`: " + x + " is not there from the repository root");
                }
        }
        if (w[0] != "glint" || w.size() < 2) continue;
        const auto option = [&](const std::string& key) -> std::string {
            for (std::size_t i = 0; i + 1 < w.size(); ++i)
                if (w[i] == key) return w[i + 1];
            return {};
        };
        if (w[1] == "export") {
            maskSize = option("--mask-size").empty() ? 256 : std::stoi(option("--mask-size"));
            cubeSize = option("--cube-size").empty() ? 256 : std::stoi(option("--cube-size"));
            std::string cmd = "cd '" + source.string() + "' && '" + GLINT_CLI_PATH + "'";
            for (std::size_t i = 1; i < w.size(); ++i) {
                std::string x = w[i];
                if (x.rfind("build/", 0) == 0) x = (build / x.substr(6)).string();
                if (i > 1 && w[i - 1] == "--out") x = (work / (std::to_string(n++) + "_" + x)).string();
                cmd += " '" + x + "'";
            }
            const fs::path log = work / ("export_" + std::to_string(n) + ".log");
            if (run(cmd + " --force -q", log) != 0)
                problems.push_back(name + ": `" + command + "` fails: " + readText(log));
        } else if (w[1] == "render") {
            const std::string lookup = option("--lookup").empty() ? "cube" : option("--lookup");
            const int want = lookup == "direct" ? maskSize / 2 : cubeSize;
            const std::string got = option("--cube-size").empty() ? "512" : option("--cube-size");
            if (std::stoi(got) != want)
                problems.push_back(name + ": `" + command + "`: --cube-size " + got + " does not match the package (it samples " +
                                   (lookup == "direct" ? "masks " + std::to_string(2 * std::stoi(got)) + " tall, the package's are " +
                                                             std::to_string(maskSize)
                                                       : "faces of " + got + ", the package's are " + std::to_string(cubeSize)) + ")");
        }
    }
    if (page.find("source tree") == std::string::npos && page.find("repository root") == std::string::npos)
        problems.push_back(name + ": the page does not say where its commands run from");
    return problems;
}

// Defect 8 of issue 27: the pages could not be followed as written (three.md ran its
// commands from the build folder, where the harness and node_modules are not; the
// `glint render` lines of godot.md and blender.md sampled masks four times taller than the
// package's). Every engine page's commands now run from a fresh clone's root; the old
// lines are caught.
TEST(EngineDocs, PagesRunFromTheRepositoryRoot) {
    const fs::path docs = fs::path(GLINT_ENGINE_SOURCE_DIR).parent_path().parent_path() / "docs";
    const fs::path work = scratch("docs_commands");
    fs::create_directories(work);
    for (const char* page : {"engines.md", "engines/three.md", "engines/godot.md", "engines/blender.md"}) {
        const std::vector<std::string> problems = pageProblems(page, readText(docs / page), work);
        for (const std::string& p : problems) ADD_FAILURE() << p;
        EXPECT_FALSE(pageCommands(readText(docs / page)).empty()) << page;
    }
    // The old lines (before issue 27) fail the same checks.
    const std::string oldGodot = "From the build folder:\n```\nglint export build/resources/angel_ring.json --target godot --out ring_godot --frames 1-24\n"
                                 "glint render build/resources/angel_ring.json --frames 1-24 --lookup direct --out ref.####.png\n```\n";
    EXPECT_EQ(pageProblems("old godot.md", oldGodot, work).size(), 2u);   // no place said, the masks' height
    const std::string oldGlsl = "From the repository root:\n```\nglint export resources/presets/angel_ring.json --target glsl --out ring_glsl\n```\n";
    EXPECT_EQ(pageProblems("old engines.md", oldGlsl, work).size(), 1u);   // the preset's mesh is not next to it
}

}  // namespace
}  // namespace glint
