#include "cli_support.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <system_error>

#include <CLI/CLI.hpp>

#include "glint/graph/preset.hpp"
#include "glint/io/character.hpp"
#include "glint/io/image.hpp"

namespace fs = std::filesystem;

namespace glint::cli {

MeshBoundsCache meshBoundsCache() {
    MeshBoundsCache c;
    c.version = GLINT_VERSION;
    const auto env = [](const char* name) -> std::optional<std::string> {
        const char* v = std::getenv(name);
        if (v == nullptr) return std::nullopt;
        return std::string(v);
    };
    if (const auto dir = env("GLINT_CACHE_DIR")) {
        c.folder = *dir;   // empty: no cache
    } else if (const auto xdg = env("XDG_CACHE_HOME"); xdg && std::filesystem::path(*xdg).is_absolute()) {
        c.folder = std::filesystem::path(*xdg) / "glint";
    } else if (const auto home = env("HOME"); home && std::filesystem::path(*home).is_absolute()) {
        c.folder = std::filesystem::path(*home) / ".cache" / "glint";
    }
    return c;
}

bool needsDefaultOrigin(const Document& doc) {
    for (const Node& n : doc.nodes())
        if (n.type == node_types::kGuideSphere && !n.params.contains("center")) return true;
    return false;
}

namespace {

std::string lowerExtension(const fs::path& file) {
    std::string ext = file.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

}  // namespace

EvalContext presetContext(const Document& doc, const fs::path& presetPath, const AssetAccess& assets,
                          std::optional<double> sceneFrameOffset, std::shared_ptr<const CharacterRig>* rigOut) {
    EvalContext ctx;
    ctx.file = presetPath.string();
    if (rigOut != nullptr) rigOut->reset();
    if (!doc.mesh) return ctx;
    const bool needsO = needsDefaultOrigin(doc);
    const std::string ext = lowerExtension(*doc.mesh);
    // Read as a character (through Assimp: skins, nodes, a head), not as a rigid OpenMesh file.
    const bool character = ext != ".obj" && ext != ".off" && ext != ".ply" && ext != ".stl" && ext != ".om";
    if (character && (needsO || doc.scene.head || ext == ".vrm")) {
        // The character as glint render binds it: its head (scene.head, a VRM's humanoid
        // head) is the model frame, O the hair's centre in it.
        const fs::path mesh = confinedMeshPath(doc, presetPath, assets);
        const auto c = std::make_shared<const Character>(loadCharacter(mesh, assets));
        const RigOptions options = rigOptions(doc, {});
        const ShotClock clock = characterClock(*c, doc, sceneFrameOffset, options.animation);
        const auto rig = std::make_shared<const CharacterRig>(c, options, clock);
        if (rigOut != nullptr) *rigOut = rig;
        return characterContext(rig, ctx.file);
    }
    // Only the bounding box is needed: from the bounds cache when these bytes were read before;
    // the mesh only where the preset may name it (confinedMeshPath, docs/security.md).
    if (needsO) ctx.defaultOrigin = meshBounds(confinedMeshPath(doc, presetPath, assets), assets, meshBoundsCache()).centre();
    return ctx;
}

void keepMeshPath(Document& doc, const fs::path& from, const fs::path& to) {
    if (!doc.mesh || !fs::path(*doc.mesh).is_relative()) return;
    const fs::path mesh = fs::absolute(resolveMeshPath(doc, from));
    std::error_code ec;
    const fs::path rel = fs::relative(mesh, fs::absolute(to).parent_path(), ec);
    doc.mesh = (ec || rel.empty() ? mesh : rel).string();
}

InputError usage(const std::string& option, const std::string& message) {
    return InputError(Diagnostic{"", option, message});
}

glm::dvec3 parseVec3(const std::string& text, const std::string& option) {
    glm::dvec3 v{};
    std::size_t at = 0;
    for (int i = 0; i < 3; ++i) {
        const std::size_t comma = text.find(',', at);
        const std::string part = text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
        double x = 0.0;
        const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), x);
        if (ec != std::errc() || end != part.data() + part.size() || part.empty() || !std::isfinite(x))
            throw usage(option, "expected three finite numbers X,Y,Z, got '" + text + "'");
        v[i] = x;
        if (i < 2 && comma == std::string::npos) throw usage(option, "expected three numbers X,Y,Z, got '" + text + "'");
        at = comma + 1;
        if (i == 2 && comma != std::string::npos) throw usage(option, "expected three numbers X,Y,Z, got '" + text + "'");
    }
    return v;
}


// Set by SIGINT / SIGTERM; the bake stops before its next image.
std::atomic<bool> gStopRequested{false};
void addShotOptions(CLI::App* c, const std::string& group, const ShotOptionTargets& t) {
    c->add_option("--scene", t.scene, "glTF/GLB/VRM or FBX file with the shot's camera, light and head node (overrides the preset's scene)")
        ->group(group);
    c->add_option("--scene-camera", t.camera, "Camera to use from --scene (default: the first)")->group(group);
    c->add_option("--scene-light", t.light, "Light to use from --scene (default: the first)")->group(group);
    c->add_option("--scene-node", t.node, "Node of --scene whose transform is the model frame (default: none)")->group(group);
    c->add_option("--scene-frame-offset", t.frameOffset,
                  "Frame numbering of --scene: the file's time t is frame t*fps+OFFSET (0: the file's own numbering); "
                  "default: the shot's first key is the preset's first frame")
        ->group(group);
    c->add_option("--asset-path", t.assetPaths,
                  "Folder besides the asset's own whose files a mesh or shot may refer to (repeatable; docs/security.md)")
        ->group(group);
}

namespace {
extern "C" void onStopSignal(int) { gStopRequested.store(true); }
}  // namespace

StopSignals::StopSignals() {
    struct sigaction sa {};
    sa.sa_handler = onStopSignal;
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGINT, &sa, &oldInt_);
    ::sigaction(SIGTERM, &sa, &oldTerm_);
}

StopSignals::~StopSignals() {
    ::sigaction(SIGINT, &oldInt_, nullptr);
    ::sigaction(SIGTERM, &oldTerm_, nullptr);
}

}  // namespace glint::cli
