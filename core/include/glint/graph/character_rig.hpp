#pragma once
// A character bound to a shot (docs/characters.md): which joint is the head (the model
// frame of the method: θ, O and p − O are taken in it), which way the head frame faces,
// which sub-meshes are the hair (they get the highlight), where O is by default, and the
// character's pose at every frame of the document's timeline.
//
// Frames map to the file's time with the shot's timing rules (docs/scene-import.md,
// "Frames and time"): t(f) = startTime + (f - startFrame) / fps, from the frame number
// alone, so every chunk of a farm render poses the character exactly as the whole render.
//
// Everything a renderer or a package exporter needs per frame is a plain value here:
// modelAt(f) (the head's world transform times the front rotation; what evaluate() takes
// through EvalContext::modelFrame), defaultOrigin() (O in that frame, constant: it rides
// the head), hair() (the highlighted sub-meshes) and deformationAt(f, model) (the joint
// matrices and morph weights in the model frame).

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "glint/graph/document.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/io/character.hpp"

namespace glint {

// Frame f of the document <-> seconds of the character file's timeline.
struct ShotClock {
    double fps = 24.0;
    double startFrame = 1.0;
    double startTime = 0.0;

    double seconds(double frame) const { return startTime + (frame - startFrame) / fps; }
    double frameAt(double seconds) const { return startFrame + (seconds - startTime) * fps; }
};

// The clock of the character in `doc` (fps = the document's): without `frameOffset` the
// earliest key of the animation used is the document's first frame (frameRange().start);
// with it the file's time t is frame t * fps + frameOffset. The same rule as setShotTiming.
ShotClock characterClock(const Character& character, const Document& doc, std::optional<double> frameOffset,
                         const AnimationChoice& animation = {});

// What the user chose; each field absent = the document's (scene.head / front / hair), then
// the automatic choice. `source` names where each came from in messages ("--head",
// "scene.head").
struct RigOptions {
    std::optional<std::string> head;
    std::string headSource = "--head";
    std::optional<FrontAxis> front;
    std::string frontSource = "--front";
    std::optional<std::string> hair;          // glob patterns, comma-separated
    std::string hairSource = "--hair";
    std::optional<std::string> subMesh;       // one sub-mesh by exact name (--submesh)
    AnimationChoice animation;
};

// The options of a document's scene (scene.head / front / hair) under `cli`'s.
RigOptions rigOptions(const Document& doc, RigOptions cli);

// True when `name` matches one of the comma-separated glob patterns (`*`, `?`, `[...]`),
// case-insensitively.
bool matchesHairPattern(std::string_view patterns, std::string_view name);

class CharacterRig : public ModelFrameSource {
public:
    // Throws InputError (file = the character's file, where = the option's source) for an
    // unknown head (listing the joints), a --hair that matches nothing (listing the
    // sub-meshes with their node and material names), an unknown --submesh or animation.
    CharacterRig(std::shared_ptr<const Character> character, const RigOptions& options, const ShotClock& clock);

    const Character& character() const { return *character_; }
    std::shared_ptr<const Character> sharedCharacter() const { return character_; }
    const ShotClock& clock() const { return clock_; }
    const AnimationChoice& animation() const { return animation_; }

    // The head node (absent: no head; the model frame is the world, or the scene's model).
    std::optional<std::size_t> headNode() const { return head_; }
    std::string headName() const;
    const std::string& headChoice() const { return headChoice_; }   // "--head", "VRM 1.0 humanoid (...)"
    FrontAxis front() const { return front_; }
    const std::string& frontChoice() const { return frontChoice_; }
    glm::dmat3 frontMatrix() const;                                   // F (frontRotation)

    // The sub-meshes that get the highlight; empty = every sub-mesh.
    const std::vector<std::size_t>& hair() const { return hair_; }
    const std::string& hairChoice() const { return hairChoice_; }
    bool isHair(std::size_t subMesh) const;

    // O by default, in the model frame: the centre of the hair's bounds at the bind pose
    // (the vertices as stored, whatever pose the file's nodes rest in; every sub-mesh's
    // when the hair is everything), taken into the head's frame at that pose (bindWorld,
    // then by F^-1) so that it rides the head; without a head, the centre of those bounds
    // at the rest pose (the mesh loadMesh gives), in the world.
    glm::dvec3 defaultOrigin() const { return origin_; }
    // Half the diagonal of that box: the size of a guide sphere drawn around the hair.
    double hairRadius() const { return hairRadius_; }

    // The head's world transform times F at frame `frame` (identity without a head).
    glm::dmat4 modelAt(double frame) const override;
    // The pose and the deformation in the model frame `modelToWorld` (usually the evaluated
    // scene's model, Evaluated::sceneState.model).
    CharacterPose poseAt(double frame) const;
    MeshDeformation deformationAt(double frame, const glm::dmat4& modelToWorld) const;
    // Whether anything moves over time (a file animation); a static character is drawn from
    // one pose.
    bool animated() const { return span_.animated; }
    const AnimationSpan& span() const { return span_; }

    // Lines for the user, one per automatic choice made ("hair: ...", "head: ..."), empty
    // when everything was chosen explicitly.
    const std::vector<std::string>& choices() const { return choices_; }

private:
    std::shared_ptr<const Character> character_;
    ShotClock clock_;
    AnimationChoice animation_;
    AnimationSpan span_;
    std::optional<std::size_t> head_;
    std::string headChoice_;
    FrontAxis front_ = FrontAxis::PlusZ;
    std::string frontChoice_;
    std::vector<std::size_t> hair_;
    std::string hairChoice_;
    glm::dvec3 origin_{0.0};
    double hairRadius_ = 0.0;
    std::vector<std::string> choices_;
};

// The evaluation context of a document drawn on `rig`'s character, named `file` in
// messages: O by default is the rig's defaultOrigin() and, when the rig has a head, the head
// is the model frame (EvalContext::modelFrame). The one rule by which glint bake, render,
// fit and export, glint-player and Glint Studio bind a document to a character
// (docs/characters.md, "The head frame, O and the front").
EvalContext characterContext(const std::shared_ptr<const CharacterRig>& rig, std::string file = {});

}  // namespace glint
