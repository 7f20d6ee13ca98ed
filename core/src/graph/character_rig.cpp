// A character bound to a shot: head, front, hair, O and the pose per frame
// (glint/graph/character_rig.hpp, docs/characters.md).
#include "glint/graph/character_rig.hpp"

#include <algorithm>
#include <cctype>

#include "glint/error.hpp"
#include "glint/graph/scene.hpp"

namespace glint {

namespace {

char lower(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }

// One glob pattern against a name, case-insensitively: '*' any run, '?' one character,
// "[abc]" / "[a-z]" / "[!a]" a class.
bool glob(std::string_view p, std::string_view s) {
    std::size_t pi = 0, si = 0, starP = std::string_view::npos, starS = 0;
    const auto classMatch = [&](std::size_t& at, char c, bool& ok) {   // p[at] == '['
        std::size_t k = at + 1;
        bool negate = false;
        if (k < p.size() && (p[k] == '!' || p[k] == '^')) negate = true, ++k;
        bool found = false;
        const std::size_t begin = k;
        while (k < p.size() && (p[k] != ']' || k == begin)) {
            if (k + 2 < p.size() && p[k + 1] == '-' && p[k + 2] != ']') {
                if (lower(p[k]) <= lower(c) && lower(c) <= lower(p[k + 2])) found = true;
                k += 3;
            } else {
                if (lower(p[k]) == lower(c)) found = true;
                ++k;
            }
        }
        if (k >= p.size()) return false;   // no closing ']': not a class
        ok = found != negate;
        at = k + 1;
        return true;
    };
    while (si < s.size()) {
        if (pi < p.size() && p[pi] == '*') {
            starP = pi++;
            starS = si;
            continue;
        }
        if (pi < p.size()) {
            bool ok = false;
            std::size_t next = pi;
            if (p[pi] == '[' && classMatch(next, s[si], ok)) {
                if (ok) {
                    pi = next;
                    ++si;
                    continue;
                }
            } else if (p[pi] == '?' || lower(p[pi]) == lower(s[si])) {
                ++pi;
                ++si;
                continue;
            }
        }
        if (starP == std::string_view::npos) return false;
        pi = starP + 1;
        si = ++starS;
    }
    while (pi < p.size() && p[pi] == '*') ++pi;
    return pi == p.size();
}

std::string trimmed(std::string_view s) {
    const auto b = s.find_first_not_of(" \t");
    if (b == std::string_view::npos) return {};
    const auto e = s.find_last_not_of(" \t");
    return std::string(s.substr(b, e - b + 1));
}

bool containsHair(std::string_view name) {
    std::string n(name);
    for (char& c : n) c = lower(c);
    return n.find("hair") != std::string::npos;
}

std::string inQuotes(std::string_view s) { return "'" + std::string(s) + "'"; }

std::string nameList(const std::vector<std::string>& names, std::size_t max = 60) {
    std::string out;
    for (std::size_t i = 0; i < names.size() && i < max; ++i) out += (i == 0 ? "" : ", ") + inQuotes(names[i]);
    if (names.size() > max) out += ", ... (" + std::to_string(names.size() - max) + " more)";
    return out;
}

// "Hair (node Head_hair, material HairMat)" for messages.
std::string subMeshLabel(const SubMesh& s) {
    std::string out = inQuotes(s.name);
    std::string extra;
    if (!s.node.empty() && s.node != s.name) extra += "node " + inQuotes(s.node);
    if (!s.material.empty()) extra += (extra.empty() ? "" : ", ") + std::string("material ") + inQuotes(s.material);
    return extra.empty() ? out : out + " (" + extra + ")";
}

}  // namespace

bool matchesHairPattern(std::string_view patterns, std::string_view name) {
    std::size_t at = 0;
    while (at <= patterns.size()) {
        const std::size_t comma = patterns.find(',', at);
        const std::string p = trimmed(patterns.substr(at, comma == std::string_view::npos ? std::string_view::npos : comma - at));
        if (!p.empty() && glob(p, name)) return true;
        if (comma == std::string_view::npos) break;
        at = comma + 1;
    }
    return false;
}

ShotClock characterClock(const Character& character, const Document& doc, std::optional<double> frameOffset,
                         const AnimationChoice& animation) {
    ShotClock c;
    c.fps = doc.fps();
    if (frameOffset) {
        c.startTime = 0.0;
        c.startFrame = *frameOffset;
    } else {
        c.startFrame = doc.frameRange().start;
        c.startTime = animationSpan(character, animation).start;
    }
    return c;
}

RigOptions rigOptions(const Document& doc, RigOptions cli) {
    if (!cli.head && doc.scene.head) {
        cli.head = doc.scene.head;
        cli.headSource = "scene.head";
    }
    if (!cli.front && doc.scene.front) {
        cli.front = doc.scene.front;
        cli.frontSource = "scene.front";
    }
    if (!cli.hair && !cli.subMesh && doc.scene.hair) {
        cli.hair = doc.scene.hair;
        cli.hairSource = "scene.hair";
    }
    return cli;
}

CharacterRig::CharacterRig(std::shared_ptr<const Character> character, const RigOptions& o, const ShotClock& clock)
    : character_(std::move(character)), clock_(clock), animation_(o.animation) {
    const Character& c = *character_;
    const std::string file = c.file.string();
    checkAnimationChoice(c, animation_);
    span_ = animationSpan(c, animation_);
    if (!(clock_.fps > 0.0)) throw InputError(Diagnostic{file, "", "the frame rate must be a positive number"});

    // ---- the head ----
    if (o.head) {
        head_ = c.findNode(*o.head);
        if (!head_) {
            const std::vector<std::string> joints = c.jointNames();
            throw InputError(Diagnostic{
                file, o.headSource,
                "no joint named " + inQuotes(*o.head) + " in " + c.file.filename().string() + "; " +
                    (joints.empty() ? std::string("the file has no nodes (a mesh without joints has no head to follow)")
                                    : std::string(c.isSkinned() ? "its joints are " : "its nodes are ") + nameList(joints))});
        }
        headChoice_ = o.headSource;
    } else if (c.vrm && c.vrm->headNode) {
        head_ = c.vrm->headNode;
        headChoice_ = std::string(c.vrm->version == 1 ? "the VRM 1.0" : "the VRM 0.x") + " humanoid's head bone (" +
                      c.vrm->headPath + ")";
        choices_.push_back("head: " + inQuotes(c.nodes[*head_].name) + ", " + headChoice_ + "; --head to choose");
    }

    // ---- the front ----
    if (o.front) {
        front_ = *o.front;
        frontChoice_ = o.frontSource;
        if (!head_) choices_.push_back("front: " + std::string(frontAxisName(front_)) + " (" + o.frontSource +
                                       ") is not used without a head bone");
    } else if (c.vrm) {
        front_ = c.vrm->version == 1 ? FrontAxis::PlusZ : FrontAxis::MinusZ;
        frontChoice_ = c.vrm->version == 1 ? "VRM 1.0 characters face +Z" : "VRM 0.x characters face -Z";
        if (head_) choices_.push_back("front: " + std::string(frontAxisName(front_)) + " of the head frame (" + frontChoice_ + ")");
    } else {
        frontChoice_ = "the default";
    }

    // ---- the hair ----
    const MeshData& mesh = c.mesh;
    std::vector<std::string> labels;
    for (const SubMesh& s : mesh.subMeshes) labels.push_back(subMeshLabel(s));
    const auto listing = [&] {
        std::string out;
        for (std::size_t i = 0; i < labels.size() && i < 60; ++i) out += (i == 0 ? "" : ", ") + labels[i];
        if (labels.size() > 60) out += ", ... (" + std::to_string(labels.size() - 60) + " more)";
        return out;
    };
    if (o.subMesh) {
        const auto s = findSubMesh(mesh, *o.subMesh);
        if (!s)
            throw InputError(Diagnostic{file, "--submesh",
                                        inQuotes(*o.subMesh) + " is not a sub-mesh of " + c.file.filename().string() +
                                            " (it has: " + listing() + ")"});
        hair_ = {*s};
        hairChoice_ = "--submesh";
    } else if (o.hair) {
        for (std::size_t i = 0; i < mesh.subMeshes.size(); ++i) {
            const SubMesh& s = mesh.subMeshes[i];
            if (matchesHairPattern(*o.hair, s.name) || (!s.node.empty() && matchesHairPattern(*o.hair, s.node)) ||
                (!s.material.empty() && matchesHairPattern(*o.hair, s.material)))
                hair_.push_back(i);
        }
        if (hair_.empty())
            throw InputError(Diagnostic{file, o.hairSource,
                                        inQuotes(*o.hair) + " matches no sub-mesh, node or material name of " +
                                            c.file.filename().string() + "; its sub-meshes are " + listing()});
        hairChoice_ = o.hairSource;
    } else if (mesh.subMeshes.size() > 1) {
        std::vector<std::string> names;
        for (std::size_t i = 0; i < mesh.subMeshes.size(); ++i) {
            const SubMesh& s = mesh.subMeshes[i];
            if (containsHair(s.name) || containsHair(s.node) || containsHair(s.material)) {
                hair_.push_back(i);
                names.push_back(s.name);
            }
        }
        if (!hair_.empty()) {
            hairChoice_ = "the sub-meshes whose sub-mesh, node or material name contains \"hair\"";
            choices_.push_back("hair: " + nameList(names) + " (names containing \"hair\"; --hair or scene.hair to choose)");
        } else {
            hairChoice_ = "every sub-mesh";
            choices_.push_back("hair: no sub-mesh, node or material name contains \"hair\", so the highlight is on every "
                               "sub-mesh (--hair or scene.hair to choose)");
        }
    } else {
        hairChoice_ = "every sub-mesh";
    }

    // ---- O: with a head, the hair's box at the bind pose (the vertices as stored: the
    // pose the skin was bound in, whatever pose the file's nodes rest in) in the world,
    // then in the head's frame at that pose (its bind matrix, bindWorld), so that O rides
    // the head. Without one, the box of the mesh as loadMesh gives it (the rest pose) ----
    const MeshData rest = head_ ? MeshData{} : restMesh(c);
    const MeshData& posed = head_ ? c.mesh : rest;
    Aabb box;
    if (hair_.empty()) {
        box = boundingBox(posed);
    } else {
        for (const std::size_t s : hair_) {
            const Aabb b = boundingBox(posed, s);
            if (!b.empty()) {
                box.extend(b.min);
                box.extend(b.max);
            }
        }
    }
    const glm::dvec3 centre = box.empty() ? glm::dvec3(0.0) : box.centre();
    hairRadius_ = box.empty() ? 0.0 : 0.5 * glm::length(box.size());
    if (head_) {
        const glm::dmat4 headBind = bindWorld(c, *head_);
        const glm::dvec3 inHead = glm::dvec3(glm::inverse(headBind) * glm::dvec4(centre, 1.0));
        origin_ = glm::transpose(frontMatrix()) * inHead;
    } else {
        origin_ = centre;
    }
}

std::string CharacterRig::headName() const { return head_ ? character_->nodes[*head_].name : std::string(); }

glm::dmat3 CharacterRig::frontMatrix() const { return frontRotation(front_); }

bool CharacterRig::isHair(std::size_t subMesh) const {
    return hair_.empty() || std::find(hair_.begin(), hair_.end(), subMesh) != hair_.end();
}

glm::dmat4 CharacterRig::modelAt(double frame) const {
    if (!head_) return glm::dmat4(1.0);
    return nodeWorldAt(*character_, *head_, clock_.seconds(frame), animation_) * glm::dmat4(frontMatrix());
}

CharacterPose CharacterRig::poseAt(double frame) const {
    return glint::poseAt(*character_, clock_.seconds(frame), animation_);
}

MeshDeformation CharacterRig::deformationAt(double frame, const glm::dmat4& modelToWorld) const {
    return deformation(*character_, poseAt(frame), modelToWorld);
}

EvalContext characterContext(const std::shared_ptr<const CharacterRig>& rig, std::string file) {
    EvalContext ctx;
    ctx.file = std::move(file);
    if (!rig) return ctx;
    ctx.defaultOrigin = rig->defaultOrigin();
    if (rig->headNode()) ctx.modelFrame = rig;
    return ctx;
}

}  // namespace glint
