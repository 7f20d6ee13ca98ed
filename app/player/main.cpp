// glint-player: a GLFW window (no Qt) that plays a preset's animation in real time on a
// mesh with core/render, the way an engine would use Glint at runtime: the engine owns
// the window, the context and the camera; Glint gets the model-local eye and light each
// frame and shades into the engine's framebuffer (docs/rendering.md).
//
//   glint-player PRESET [--mesh FILE] [--submesh NAME] [--size WxH]
//                [--frames N --screenshot FILE]
//
// Mouse: left drag orbits, right (or middle) drag pans, wheel zooms. Keys: Space
// pause/play, Left/Right step a frame, Home back to the shot's camera, L cube/direct
// lookup, V next debug view, O outline, G guide sphere, Esc quit. The title bar shows
// the frame, fps and frame time.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "glint/error.hpp"
#include "glint/graph/character_rig.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/preset.hpp"
#include "glint/graph/scene.hpp"
#include "glint/io/image.hpp"
#include "glint/io/mesh.hpp"
#include "glint/render/headless.hpp"
#include "glint/render/renderer.hpp"

namespace fs = std::filesystem;

namespace {

constexpr int kExitOk = 0, kExitFailure = 1, kExitUsage = 2;

// The viewer's camera: an orbit around a target, taken over from the shot's camera the
// first time the user drags.
struct ViewerCamera {
    bool user = false;
    glm::dvec3 target{0.0};
    double azimuth = 0.0, elevation = 0.0, distance = 5.0;   // degrees, degrees, units

    void takeOver(const glint::render::ViewCamera& c) {
        if (user) return;
        user = true;
        target = c.target;
        const glm::dvec3 r = c.eye - c.target;
        distance = std::max(glm::length(r), 1e-6);
        elevation = glm::degrees(std::asin(std::clamp(r.y / distance, -1.0, 1.0)));
        azimuth = glm::degrees(std::atan2(r.x, r.z));
    }
    glm::dvec3 eye() const { return glint::orbitEye(target, glint::Orbit{azimuth, elevation, distance}); }
};

struct Player {
    glint::Document doc;
    glint::EvalContext ctx;
    glint::render::RenderSettings settings;
    ViewerCamera camera;
    glint::render::ViewCamera lastCamera;
    double frame = 1.0;
    bool playing = true;
    bool dragging = false, panning = false;
    double lastX = 0.0, lastY = 0.0;
};

Player* playerOf(GLFWwindow* w) { return static_cast<Player*>(glfwGetWindowUserPointer(w)); }

void onMouseButton(GLFWwindow* w, int button, int action, int /*mods*/) {
    Player& p = *playerOf(w);
    const bool down = action == GLFW_PRESS;
    if (button == GLFW_MOUSE_BUTTON_LEFT) p.dragging = down;
    if (button == GLFW_MOUSE_BUTTON_RIGHT || button == GLFW_MOUSE_BUTTON_MIDDLE) p.panning = down;
    glfwGetCursorPos(w, &p.lastX, &p.lastY);
    if (down) p.camera.takeOver(p.lastCamera);
}

void onCursor(GLFWwindow* w, double x, double y) {
    Player& p = *playerOf(w);
    const double dx = x - p.lastX, dy = y - p.lastY;
    p.lastX = x;
    p.lastY = y;
    if (p.dragging) {
        p.camera.azimuth -= dx * 0.4;
        p.camera.elevation = std::clamp(p.camera.elevation + dy * 0.4, -89.0, 89.0);
    } else if (p.panning) {
        const glm::dvec3 eye = p.camera.eye();
        const glm::dvec3 forward = glm::normalize(p.camera.target - eye);
        const glm::dvec3 right = glm::normalize(glm::cross(forward, glm::dvec3(0.0, 1.0, 0.0)));
        const glm::dvec3 up = glm::cross(right, forward);
        const double scale = p.camera.distance * 0.0015;
        p.camera.target += (-dx * right + dy * up) * scale;
    }
}

void onScroll(GLFWwindow* w, double /*dx*/, double dy) {
    Player& p = *playerOf(w);
    p.camera.takeOver(p.lastCamera);
    p.camera.distance = std::clamp(p.camera.distance * std::pow(0.9, dy), 1e-3, 1e6);
}

void onKey(GLFWwindow* w, int key, int /*scancode*/, int action, int /*mods*/) {
    if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
    Player& p = *playerOf(w);
    const glint::FrameRange range = p.doc.frameRange();
    switch (key) {
        case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(w, GLFW_TRUE); break;
        case GLFW_KEY_SPACE: p.playing = !p.playing; break;
        case GLFW_KEY_RIGHT: p.frame = std::min<double>(std::floor(p.frame) + 1, range.end); break;
        case GLFW_KEY_LEFT: p.frame = std::max<double>(std::ceil(p.frame) - 1, range.start); break;
        case GLFW_KEY_HOME: p.camera.user = false; break;
        case GLFW_KEY_L:
            p.settings.lookup = p.settings.lookup == glint::render::HighlightLookup::CubeMap
                                    ? glint::render::HighlightLookup::Direct
                                    : glint::render::HighlightLookup::CubeMap;
            break;
        case GLFW_KEY_V: {
            const auto& views = glint::render::allDebugViews();
            const auto it = std::find(views.begin(), views.end(), p.settings.view);
            p.settings.view = views[static_cast<std::size_t>((it - views.begin() + 1) % static_cast<long>(views.size()))];
            break;
        }
        case GLFW_KEY_O: p.settings.outline = !p.settings.outline; break;
        case GLFW_KEY_G: p.settings.guideSphere = !p.settings.guideSphere; break;
        default: break;
    }
}

std::pair<int, int> parseSize(const std::string& text) {
    const std::size_t x = text.find('x');
    int w = 0, h = 0;
    if (x == std::string::npos) return {0, 0};
    std::from_chars(text.data(), text.data() + x, w);
    std::from_chars(text.data() + x + 1, text.data() + text.size(), h);
    return {w, h};
}

int run(int argc, char** argv) {
    CLI::App app{"glint-player: plays a Glint preset on a mesh in real time (GLFW, OpenGL 4.1)"};
    std::string preset, meshFile, submesh, head, hair, front, animation, size = "960x720", screenshot;
    std::vector<std::string> assetPaths;
    int frames = 0;
    app.add_option("preset", preset, "Preset file (JSON)")->required();
    app.add_option("--mesh", meshFile, "Mesh to show (default: the preset's mesh)");
    app.add_option("--submesh", submesh, "Apply the highlight to this sub-mesh only");
    app.add_option("--head", head, "The mesh file's head joint, the model frame (default: the preset's scene.head, a VRM's head)");
    app.add_option("--hair", hair, "Glob patterns of the hair sub-meshes (default: scene.hair, else names containing \"hair\")")
        ->excludes("--submesh");
    app.add_option("--front", front, "Which axis of the head frame the character faces (default +Z; VRM 0.x: -Z)");
    app.add_option("--animation", animation, "The mesh file's animation to play (default: each node's first)");
    app.add_option("--asset-path", assetPaths,
                   "Folder besides the preset's and the mesh's own whose files they may name (repeatable; docs/security.md)");
    app.add_option("--size", size, "Window size WIDTHxHEIGHT (default 960x720)");
    app.add_option("--frames", frames, "Render this many frames, then quit (with --screenshot: save the last one)")
        ->check(CLI::Range(1, 1000000));
    app.add_option("--screenshot", screenshot, "Save the last frame to this .png (needs --frames)")->needs("--frames");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return app.exit(e);
        std::cerr << "glint-player: " << e.what() << "\n";
        return kExitUsage;
    }
    const auto [width, height] = parseSize(size);
    if (width < 16 || height < 16 || width > 16384 || height > 16384) {
        std::cerr << "glint-player: --size: expected WIDTHxHEIGHT of at least 16x16, got '" << size << "'\n";
        return kExitUsage;
    }
    if (!screenshot.empty() && fs::path(screenshot).extension() != ".png") {
        std::cerr << "glint-player: --screenshot: write a .png, got '" << screenshot << "'\n";
        return kExitUsage;
    }

    Player p;
    p.doc = glint::loadPreset(preset);
    fs::path meshPath = meshFile;
    if (meshPath.empty()) {
        if (!p.doc.mesh) {
            std::cerr << "glint-player: " << preset << " names no mesh: pass --mesh FILE\n";
            return kExitUsage;
        }
    }
    const glint::AssetAccess assets = glint::assetAccessFromFolders(assetPaths, "--asset-path");
    // The preset's mesh is confined like an asset's references (docs/security.md); --mesh is the user's own choice.
    if (meshPath.empty()) meshPath = glint::confinedMeshPath(p.doc, preset, assets);
    const auto character = std::make_shared<const glint::Character>(glint::loadCharacter(meshPath, assets));
    const glint::MeshData& mesh = character->mesh;
    glint::RigOptions cli;
    if (!head.empty()) cli.head = head;
    if (!hair.empty()) cli.hair = hair;
    if (!submesh.empty()) cli.subMesh = submesh;
    if (!front.empty()) {
        cli.front = glint::frontAxisFromName(front);
        if (!cli.front) {
            std::cerr << "glint-player: --front: unknown axis '" << front << "' (known: +Z, -Z, +X, -X, +Y, -Y)\n";
            return kExitUsage;
        }
    }
    cli.animation.animation = animation;
    const glint::RigOptions options = glint::rigOptions(p.doc, cli);
    const auto rig = std::make_shared<const glint::CharacterRig>(character, options,
                                                                  glint::characterClock(*character, p.doc, std::nullopt, options.animation));
    for (const std::string& line : rig->choices()) std::cerr << "glint-player: " << meshPath.string() << ": " << line << "\n";
    const bool deform = !character->skin.empty() && (rig->headNode() || rig->animated());
    p.ctx = glint::characterContext(rig, preset);
    p.settings.highlightSubMeshes = rig->hair();
    if (!rig->hair().empty() || rig->headNode()) p.settings.guideSphereRadius = rig->hairRadius();
    glint::FrameRange range = p.doc.frameRange();
    // A preset without a range of its own plays the character's animation through.
    if (!p.doc.explicitFrameRange() && rig->animated())
        range.end = std::max(range.end, static_cast<int>(std::ceil(rig->clock().frameAt(rig->span().end) - 1e-6)));
    p.frame = range.start;
    (void)glint::evaluate(p.doc, p.ctx);   // bad input is reported before a window opens

    glfwSetErrorCallback([](int code, const char* text) { std::cerr << "glint-player: GLFW error " << code << ": " << text << "\n"; });
    if (!glfwInit()) {
        std::cerr << "glint-player: cannot initialise GLFW (no display? run under xvfb-run, or use 'glint render' headless)\n";
        return kExitFailure;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 1);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_FALSE);
    if (!screenshot.empty()) glfwWindowHint(GLFW_VISIBLE, GLFW_TRUE);
    GLFWwindow* window = glfwCreateWindow(width, height, "glint-player", nullptr, nullptr);
    if (!window) {
        glfwTerminate();
        std::cerr << "glint-player: cannot open an OpenGL 4.1 core window\n";
        return kExitFailure;
    }
    glfwMakeContextCurrent(window);
    glfwSwapInterval(frames > 0 ? 0 : 1);
    glfwSetWindowUserPointer(window, &p);
    glfwSetMouseButtonCallback(window, onMouseButton);
    glfwSetCursorPosCallback(window, onCursor);
    glfwSetScrollCallback(window, onScroll);
    glfwSetKeyCallback(window, onKey);

    int status = kExitOk;
    {
        glint::render::Renderer renderer;
        renderer.setMesh(mesh, deform ? &character->skin : nullptr);
        for (const std::string& w : renderer.warnings()) std::cerr << "glint-player: warning: " << w << "\n";
        std::cerr << "glint-player: " << glint::render::Renderer::contextDescription() << "\n";
        double last = glfwGetTime(), fpsTime = last, shownFps = 0.0, shownMs = 0.0;
        int fpsFrames = 0;
        int rendered = 0;
        while (!glfwWindowShouldClose(window)) {
            const double now = glfwGetTime();
            if (p.playing && frames == 0) {
                p.frame += (now - last) * p.doc.fps();
                const double length = range.end - range.start + 1;
                if (p.frame >= range.end + 1) p.frame = range.start + std::fmod(p.frame - range.start, length);
            } else if (p.playing && frames > 0) {
                p.frame = range.start + std::fmod(static_cast<double>(rendered), range.end - range.start + 1.0);
            }
            last = now;
            glint::EvalContext ctx = p.ctx;
            ctx.frame = p.frame;
            const glint::Evaluated evaluated = glint::evaluate(p.doc, ctx);
            glint::render::FrameInputs in = glint::render::frameInputs(evaluated);
            if (deform) in.deformation = rig->deformationAt(p.frame, evaluated.sceneState.model);
            p.lastCamera = in.camera;
            if (p.camera.user) {
                in.camera.target = p.camera.target;
                in.camera.eye = p.camera.eye();
                in.camera.up = {0.0, 1.0, 0.0};
                in.scene.eye = in.camera.eye;   // the highlight follows the viewer
            }
            int fbw = 0, fbh = 0;
            glfwGetFramebufferSize(window, &fbw, &fbh);
            const double t0 = glfwGetTime();
            renderer.render(in, p.settings, {0, fbw, fbh});
            ++rendered;
            if (frames > 0 && rendered >= frames) {
                if (!screenshot.empty()) {
                    const glint::render::Rgba8Image img = glint::render::readTarget({0, fbw, fbh});
                    glint::writeDisplayImage(screenshot, img.width, img.height, img.rgba.data());
                    std::cout << screenshot << "\n";
                }
                glfwSwapBuffers(window);
                break;
            }
            glfwSwapBuffers(window);
            shownMs = (glfwGetTime() - t0) * 1000.0;
            ++fpsFrames;
            if (now - fpsTime >= 0.5) {
                shownFps = fpsFrames / (now - fpsTime);
                fpsTime = now;
                fpsFrames = 0;
                char title[200];
                std::snprintf(title, sizeof title, "glint-player — %s — frame %.1f/%d — %.1f fps (%.1f ms) — %s lookup, %s view%s",
                              p.doc.name.c_str(), p.frame, range.end, shownFps, shownMs,
                              std::string(glint::render::lookupName(p.settings.lookup)).c_str(),
                              std::string(glint::render::debugViewName(p.settings.view)).c_str(), p.playing ? "" : " (paused)");
                glfwSetWindowTitle(window, title);
            }
            glfwPollEvents();
        }
    }
    glfwDestroyWindow(window);
    glfwTerminate();
    return status;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const glint::InputError& e) {
        for (const auto& d : e.diagnostics()) std::cerr << "glint-player: " << d.format() << "\n";
        return kExitUsage;
    } catch (const std::exception& e) {
        std::cerr << "glint-player: " << e.what() << "\n";
        return kExitFailure;
    }
}
