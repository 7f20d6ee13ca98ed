#pragma once
// The open document as the Studio edits it: the core Document, the mesh it applies to,
// the file it came from and its undo stack. Every edit of every panel (UV canvas,
// inspector, node editor, timeline, curve editor) goes through edit(): the change is
// made on a copy, checked by the core operations, and pushed as one undo command that
// stores the document before and after (documents are small: restoring a snapshot is
// exact and cheap). Drags pass an interaction id so that all the moves of one drag
// merge into one command.
//
// What an edit touched travels with it (documentEdited's DocumentChange), so panels
// redraw only what changed; the displayed evaluation is made once per state and shared
// by every panel (displayed()); and the masks are rasterized into one MaskStore that the
// UV canvas and the preview share (docs/studio.md, "What a change redraws").

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <QHash>
#include <QObject>
#include <QString>
#include <QTimer>
#include <QUndoStack>

#include "glint/bake/layer_masks.hpp"
#include "glint/graph/document.hpp"
#include "glint/graph/document_diff.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/character_rig.hpp"
#include "glint/io/character.hpp"
#include "glint/io/mesh.hpp"

namespace glint::ui {

class DocumentSession : public QObject {
    Q_OBJECT
public:
    explicit DocumentSession(QObject* parent = nullptr);
    ~DocumentSession() override;

    const Document& document() const { return document_; }
    QUndoStack* undoStack() { return &undo_; }

    // Applies `fn` to a copy of the document and, if it returns without throwing and
    // changed something, pushes one undo command named `text` and emits
    // documentChanged(). A glint::InputError from `fn` leaves the document untouched and
    // is rethrown. `interaction` != 0: consecutive edits with the same id merge into one
    // command (one drag = one undo step); get a fresh id from newInteraction().
    void edit(const QString& text, const std::function<void(Document&)>& fn,
              std::uint64_t interaction = 0);
    std::uint64_t newInteraction() { return ++lastInteraction_; }

    // New / Open: replaces the document, clears the undo stack, marks it clean.
    void reset(Document doc, const QString& filePath);
    QString filePath() const { return filePath_; }
    void setFilePath(const QString& path);   // after Save As
    // The document is about to be saved at `toPreset`: its mesh path, relative to
    // `fromPreset`'s folder (the file so far; empty: the working folder), is rewritten
    // to name the same file from the new folder, in the document and in every state of the
    // undo history alike, so that undo and redo keep naming that file. No undo step.
    void rebaseMeshPaths(const QString& fromPreset, const QString& toPreset);
    bool isModified() const { return !undo_.isClean(); }
    void markSaved() { undo_.setClean(); }

    // The mesh the highlight is shown on (absent: none loaded) and the file it came from.
    const MeshData* mesh() const { return mesh_ ? &*mesh_ : nullptr; }
    QString meshPath() const { return meshPath_; }
    void setMesh(std::optional<MeshData> mesh, const QString& path);
    // A character (docs/characters.md): its mesh is the mesh on show, skinned and posed at
    // the current frame; its rig (head, front, hair from the document's scene.head / front /
    // hair, else the automatic choices) gives the model frame and O. setMesh drops it.
    void setCharacter(std::shared_ptr<const Character> character, const QString& path);
    const Character* character() const { return character_.get(); }
    const CharacterRig* rig() const { return rig_.get(); }
    // Why the document's head or hair could not be used (the rig then uses the automatic
    // choices); empty when they could.
    const QString& rigProblem() const { return rigProblem_; }
    // The character's joint matrices and morph weights at the current frame, in the model
    // frame of `evaluated` (empty without a character that moves).
    MeshDeformation deformationNow(const Evaluated& evaluated) const;
    bool drawsDeformed() const;
    // The sub-mesh the highlight applies to (absent: all); its bounding-box centre is the
    // default guide-sphere centre.
    std::optional<std::size_t> highlightSubMesh() const { return highlightSubMesh_; }
    // True when the saved file, read by the command line (glint bake, glint export), gives
    // what the Studio shows: a file, no unsaved changes, and a guide sphere whose centre
    // comes from the mesh only when the mesh on show is the whole mesh the file names.
    bool savedFileIsAsShown() const;
    void setHighlightSubMesh(std::optional<std::size_t> index);

    // The evaluation context: default O from the mesh (or sub-mesh), this file, the
    // current time.
    EvalContext evalContext() const;
    // Evaluates at the current time; the InputError's diagnostics say why it can't.
    Evaluated evaluateNow() const;

    // The time shown (fractional while playing); not part of the undo history.
    double currentFrame() const { return currentFrame_; }
    void setCurrentFrame(double frame);

    // The node the panels show (inspector, UV canvas, timeline, curve editor); empty for
    // none. When an undo or redo removes it, the first highlight layer becomes current.
    QString currentNode() const { return currentNode_; }
    void setCurrentNode(const QString& id);

    // --- added for the Studio's preview, canvas and inspector -----------------------------
    // The eye of the 3D preview's free camera, model-local. When set (the preview's
    // "highlight follows the view" mode), displayed() drives du, dv with it instead of the
    // scene camera; absent: the scene camera.
    std::optional<glm::dvec3> viewEye() const { return viewEye_; }
    void setViewEye(std::optional<glm::dvec3> eye);

    // Values typed into an animated channel at the current frame but not keyed yet (the
    // inspector's "changed, not keyed" state). They show in displayed() until the frame
    // changes, the document changes under them, or commitPending() keys them.
    using ChannelKey = std::pair<std::string, std::string>;   // (owner, channel)
    const std::map<ChannelKey, double>& pendingValues() const { return pending_; }
    void setPendingValue(const std::string& owner, const std::string& channel, double value);
    void clearPending();
    // Keys the pending value of a channel at the current frame (one undo step). False if none.
    bool commitPending(const std::string& owner, const std::string& channel);

    // The key rule (docs/studio.md, "Keys"), one place for every panel that edits a value
    // at the current frame (inspector, UV canvas points and gizmo): each channel of `owner`
    // keyed at this frame gets its key moved; an animated channel without a key here keeps
    // its curve and the value becomes pending ("changed, not keyed"); a channel that isn't
    // animated gets the value as its static value (Document::setStaticValues; an unset
    // guide-sphere centre starts from the mesh's). `alsoDo`, if given, runs first in the
    // same edit (the static part of a shape edit). One undo step named `text` (merged by
    // `interaction` like edit()); throws InputError like edit(), changing nothing.
    struct AtFrame {
        std::vector<std::string> keyed, pending, set;   // stored channel names
    };
    AtFrame setChannelsAtFrame(const QString& text, const std::string& owner,
                               const std::vector<std::pair<std::string, double>>& values, std::uint64_t interaction = 0,
                               const std::function<void(Document&)>& alsoDo = {});
    // The node's shape as the panels show it: at the current frame, pending values in.
    std::optional<Shape> displayedShape(const std::string& node) const;

    // Where the current highlight differs between the view camera and the shot camera: the
    // first layer whose (du, dv) at the current frame is not the same (within 1e-5) with the
    // preview's view eye as with the document's scene camera, which is what a bake and
    // `glint bake` use. Absent when no view eye is set or every layer agrees.
    struct ViewShotDifference {
        std::string layer;
        Offset view, shot;
    };
    std::optional<ViewShotDifference> viewShotDifference() const;
    // The same from a displayed() result: its scene.eye (the view's, when set)
    // against its sceneState.eye (the shot's).
    static std::optional<ViewShotDifference> viewShotDifference(const Evaluated& displayed);

    // A Pose drag in the preview (docs/studio.md, "Poses and Fit"): while the drag goes on,
    // displayed() shows `layer` moved by `shift` on the canvas (a translate after its
    // operations), so the grabbed spot stays under the cursor; the document is not
    // changed until the drag ends and records the pose. Counts as an interaction (the
    // preview draws its draft frame meanwhile).
    struct PoseDrag {
        std::string layer;
        glm::dvec2 shift{0.0};
        bool operator==(const PoseDrag&) const = default;
    };
    const std::optional<PoseDrag>& poseDrag() const { return poseDrag_; }
    void setPoseDrag(std::optional<PoseDrag> drag);
    // Asks the preview to look from `eye` (model-local) at O: a pose's view.
    void requestViewFrom(const glm::dvec3& eye) { emit viewRequested(eye); }
    // The last Fit's report for a layer (pose_edits.hpp describeFit), shown by the inspector.
    QString fitReport(const QString& id) const { return fitReports_.value(id); }
    void setFitReport(const QString& id, const QString& text) { fitReports_.insert(id, text); }

    // A note about how a layer was made ("alpha, beta ... from the layer 'ring'"), shown by
    // the inspector; not part of the document or its history.
    QString layerNote(const QString& id) const { return layerNotes_.value(id); }
    void setLayerNote(const QString& id, const QString& note) { layerNotes_.insert(id, note); }

    // The document with the pending values keyed in (what the panels show).
    Document displayedDocument() const;
    // displayedDocument() evaluated at the current frame, with the view eye applied; made
    // once per state (document, frame, pending values, view eye, mesh, file) and shared by
    // every panel. Throws the evaluation's InputError each time it is asked for a state
    // that does not evaluate.
    std::shared_ptr<const Evaluated> displayed() const;
    // Counts the evaluations displayed() made (tests, the latency benchmark).
    std::uint64_t displayedEvaluations() const { return evaluations_; }
    // Bumped by every change that can change what the panels show.
    std::uint64_t revision() const { return revision_; }

    // The masks of the layers, shared by the UV canvas and the preview's renderer.
    const std::shared_ptr<MaskStore>& maskStore() const { return maskStore_; }
    // The UV canvas draws the masks this high (512 x 256 texels); the preview's draft frame
    // while dragging uses the same height, so one rasterization serves both.
    static constexpr int kCanvasMaskHeight = 256;

    // A drag in progress: edits with an interaction id arrived in the last
    // kSettleMilliseconds. The preview draws a cheaper frame meanwhile and refines when
    // interactionSettled() comes (the mouse stopped or was released: endInteraction()).
    bool interactionActive() const { return interactionActive_; }
    void endInteraction();
    static constexpr int kSettleMilliseconds = 250;

signals:
    void viewEyeChanged();
    void pendingChanged();
    void poseDragChanged();
    void viewRequested(const glm::dvec3& eye);
    // After every edit, undo and redo, before documentChanged: what it changed.
    void documentEdited(const glint::DocumentChange& change);
    void documentChanged();   // after every edit, undo, redo and reset
    void interactionSettled();
    // After an undo or redo (not a new edit), before documentChanged: panels drop what was
    // about the state left (a status text, a tool mode, a half-drawn outline).
    void historyMoved();
    void meshChanged();
    void currentFrameChanged(double frame);
    void currentNodeChanged(const QString& id);
    void filePathChanged(const QString& path);

private:
    friend class SnapshotCommand;
    void restore(const Document& doc);
    void touch() { ++revision_; }
    void announce(const DocumentChange& change);   // documentEdited, then documentChanged
    void updateMeshCentre();

    Document document_;
    QUndoStack undo_;
    QString filePath_;
    std::optional<MeshData> mesh_;
    std::shared_ptr<const Character> character_;
    std::shared_ptr<const CharacterRig> rig_;
    QString rigProblem_;
    std::string rigKey_;   // the document's values the rig was made from
    void updateRig();
    QString meshPath_;
    std::optional<std::size_t> highlightSubMesh_;
    std::optional<glm::dvec3> meshCentre_;   // of the mesh or the highlight sub-mesh
    double currentFrame_ = 1.0;
    QString currentNode_;
    std::uint64_t lastInteraction_ = 0;
    bool pushing_ = false;   // inside edit(): the command's first redo is not a history move
    std::optional<glm::dvec3> viewEye_;
    std::optional<PoseDrag> poseDrag_;
    std::map<ChannelKey, double> pending_;
    QHash<QString, QString> layerNotes_;
    QHash<QString, QString> fitReports_;
    std::uint64_t revision_ = 1;
    mutable std::uint64_t cachedRevision_ = 0;
    mutable std::shared_ptr<const Evaluated> cached_;
    mutable std::exception_ptr cachedError_;
    mutable std::uint64_t evaluations_ = 0;
    std::shared_ptr<MaskStore> maskStore_;
    bool interactionActive_ = false;
    QTimer settle_;
};

}  // namespace glint::ui
