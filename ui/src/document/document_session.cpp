#include "glint/ui/document/document_session.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <QFileInfo>
#include <QUndoCommand>

#include "glint/graph/node_type.hpp"
#include "glint/graph/preset.hpp"
#include "glint/ui/document/document_helpers.hpp"

namespace glint::ui {

// One undoable edit: the document before and after.
class SnapshotCommand : public QUndoCommand {
public:
    SnapshotCommand(DocumentSession* session, const QString& text, Document before, Document after,
                    std::uint64_t interaction)
        : QUndoCommand(text), session_(session), before_(std::move(before)), after_(std::move(after)),
          interaction_(interaction) {}

    // The mesh path of both states, rewritten (Save As into another folder).
    void rebaseMesh(const std::function<void(Document&)>& fn) {
        fn(before_);
        fn(after_);
    }
    void undo() override { session_->restore(before_); }
    void redo() override { session_->restore(after_); }
    // Qt merges commands whose id() is equal and not -1; the interaction decides.
    int id() const override { return interaction_ == 0 ? -1 : 1; }
    bool mergeWith(const QUndoCommand* other) override {
        const auto* o = dynamic_cast<const SnapshotCommand*>(other);
        if (o == nullptr || o->interaction_ != interaction_ || interaction_ == 0) return false;
        after_ = o->after_;
        setObsolete(after_ == before_);   // a drag that ends where it began leaves no step
        return true;
    }

private:
    DocumentSession* session_;
    Document before_;
    Document after_;
    std::uint64_t interaction_;
};

// The shared mask store keeps, besides the masks in use, recent ones up to this size, so
// that undo, redo and a drag back over earlier shapes find their masks again.
constexpr std::size_t kMaskStoreBytes = std::size_t{96} << 20;

DocumentSession::DocumentSession(QObject* parent)
    : QObject(parent), maskStore_(std::make_shared<MaskStore>(kMaskStoreBytes)) {
    settle_.setSingleShot(true);
    settle_.setInterval(kSettleMilliseconds);
    connect(&settle_, &QTimer::timeout, this, &DocumentSession::endInteraction);
}

void DocumentSession::endInteraction() {
    settle_.stop();
    if (!interactionActive_) return;
    interactionActive_ = false;
    emit interactionSettled();
}
DocumentSession::~DocumentSession() {
    undo_.clear();   // the commands point back at this session
}

void DocumentSession::edit(const QString& text, const std::function<void(Document&)>& fn,
                           std::uint64_t interaction) {
    Document copy = document_;
    fn(copy);   // throws: nothing changed
    if (copy == document_) return;
    if (interaction != 0) {
        interactionActive_ = true;
        settle_.start();
    } else {
        endInteraction();   // a discrete edit: whatever was being dragged is done
    }
    pushing_ = true;
    undo_.push(new SnapshotCommand(this, text, document_, std::move(copy), interaction));
    pushing_ = false;
}

void DocumentSession::restore(const Document& doc) {
    const DocumentChange change = diffDocuments(document_, doc);
    document_ = doc;
    touch();
    if (!pending_.empty()) {
        pending_.clear();
        emit pendingChanged();
    }
    if (!currentNode_.isEmpty() && document_.findNode(currentNode_.toStdString()) == nullptr) {
        // Every panel shows the same node: the first layer rather than each its own fallback.
        const auto layers = highlightLayers(document_);
        currentNode_ = layers.empty() ? QString() : QString::fromStdString(layers.front());
        emit currentNodeChanged(currentNode_);
    }
    if (!pushing_) {
        endInteraction();   // an undo or redo: the frames shown are final ones again
        emit historyMoved();
    }
    announce(change);
    // An undo or redo that shrank the shot's range (a keyed node gone) keeps the playhead in it.
    if (!pushing_) {
        const FrameRange range = document_.frameRange();
        if (currentFrame_ < range.start || currentFrame_ > range.end)
            setCurrentFrame(std::clamp(currentFrame_, static_cast<double>(range.start), static_cast<double>(range.end)));
    }
}

void DocumentSession::announce(const DocumentChange& change) {
    updateRig();
    emit documentEdited(change);
    emit documentChanged();
}

void DocumentSession::reset(Document doc, const QString& filePath) {
    undo_.clear();
    pending_.clear();
    document_ = std::move(doc);
    touch();
    currentFrame_ = document_.frame;
    setFilePath(filePath);
    currentNode_.clear();
    undo_.setClean();
    emit currentNodeChanged(currentNode_);
    emit currentFrameChanged(currentFrame_);
    announce(DocumentChange::everything());
}

void DocumentSession::setFilePath(const QString& path) {
    if (path == filePath_) return;
    filePath_ = path;
    touch();
    emit filePathChanged(path);
}

void DocumentSession::rebaseMeshPaths(const QString& fromPreset, const QString& toPreset) {
    namespace fs = std::filesystem;
    const fs::path fromDir = fromPreset.isEmpty() ? fs::current_path() : fs::absolute(fromPreset.toStdString()).parent_path();
    const auto rebase = [&](Document& d) {
        if (!d.mesh) return;
        const fs::path m(*d.mesh);
        d.mesh = meshPathFor((m.is_relative() ? fromDir / m : m).lexically_normal().string(), toPreset.toStdString());
    };
    for (int i = 0; i < undo_.count(); ++i)
        if (auto* c = dynamic_cast<SnapshotCommand*>(const_cast<QUndoCommand*>(undo_.command(i)))) c->rebaseMesh(rebase);
    const Document before = document_;
    rebase(document_);
    if (document_ == before) return;
    touch();
    announce(diffDocuments(before, document_));
}

void DocumentSession::setMesh(std::optional<MeshData> mesh, const QString& path) {
    mesh_ = std::move(mesh);
    meshPath_ = path;
    character_.reset();
    rig_.reset();
    rigProblem_.clear();
    rigKey_.clear();
    highlightSubMesh_.reset();
    updateMeshCentre();
    touch();
    emit meshChanged();
    announce(DocumentChange::contextOnly());   // the default O may have moved
}

void DocumentSession::setCharacter(std::shared_ptr<const Character> character, const QString& path) {
    mesh_ = character->mesh;
    meshPath_ = path;
    character_ = std::move(character);
    highlightSubMesh_.reset();
    rigKey_.clear();
    updateRig();
    touch();
    emit meshChanged();
    announce(DocumentChange::contextOnly());
}

// The rig from the document's scene.head / front / hair and timing, made again only when
// one of them (or the character) changed: making it poses the character once.
void DocumentSession::updateRig() {
    if (!character_) return;
    const Scene& sc = document_.scene;
    const std::string key = sc.head.value_or("\x01") + '\n' + (sc.front ? std::string(frontAxisName(*sc.front)) : "") + '\n' +
                            sc.hair.value_or("\x01") + '\n' + std::to_string(document_.fps()) + '\n' +
                            std::to_string(document_.frameRange().start) + '\n' +
                            (highlightSubMesh_ ? std::to_string(*highlightSubMesh_) : std::string("-"));
    if (rig_ && key == rigKey_) return;
    rigKey_ = key;
    RigOptions cli;
    if (highlightSubMesh_) cli.subMesh = character_->mesh.subMeshes[*highlightSubMesh_].name;
    const RigOptions options = rigOptions(document_, cli);
    const ShotClock clock = characterClock(*character_, document_, std::nullopt, options.animation);
    rigProblem_.clear();
    try {
        rig_ = std::make_shared<const CharacterRig>(character_, options, clock);
    } catch (const InputError& e) {
        // A head or hair the character lacks (typed in the preset): shown, and the automatic
        // choices are used meanwhile.
        rigProblem_ = QString::fromUtf8(e.what());
        rig_ = std::make_shared<const CharacterRig>(character_, RigOptions{}, clock);
    }
    meshCentre_ = rig_->defaultOrigin();
}

bool DocumentSession::drawsDeformed() const {
    return rig_ && character_ && !character_->skin.empty() && (rig_->headNode() || rig_->animated());
}

MeshDeformation DocumentSession::deformationNow(const Evaluated& evaluated) const {
    if (!drawsDeformed()) return {};
    return rig_->deformationAt(evaluated.frame, evaluated.sceneState.model);
}

void DocumentSession::setHighlightSubMesh(std::optional<std::size_t> index) {
    if (index && (!mesh_ || *index >= mesh_->subMeshes.size())) index.reset();
    highlightSubMesh_ = index;
    updateMeshCentre();
    touch();
    emit meshChanged();
    announce(DocumentChange::contextOnly());
}

// The default O, kept: a bounding box over every vertex is asked for by every evaluation
// and check, several times per edit.
void DocumentSession::updateMeshCentre() {
    meshCentre_.reset();
    if (!mesh_) return;
    if (rig_) {   // a character: O from its hair, in the head's frame when it has one
        rigKey_.clear();
        updateRig();
        return;
    }
    const Aabb box = highlightSubMesh_ ? boundingBox(*mesh_, *highlightSubMesh_) : boundingBox(*mesh_);
    if (!box.empty()) meshCentre_ = box.centre();
}

bool DocumentSession::savedFileIsAsShown() const {
    if (filePath().isEmpty() || isModified()) return false;
    bool usesMesh = false;   // a guide sphere whose centre comes from the mesh
    for (const Node& n : document_.nodes())
        if (n.type == node_types::kGuideSphere && !n.params.contains("center")) usesMesh = true;
    if (!usesMesh) return true;
    // The command line takes that centre from the whole mesh the file names.
    if (!document_.mesh || meshPath().isEmpty() || highlightSubMesh()) return false;
    const QString named = QString::fromStdString(resolveMeshPath(document_, filePath().toStdString()).string());
    return QFileInfo(named).absoluteFilePath() == QFileInfo(meshPath()).absoluteFilePath();
}

EvalContext DocumentSession::evalContext() const {
    // A character is bound to the document as glint bake, render, fit and export bind it
    // (characterContext); a rigid mesh gives O from its (sub-mesh's) box.
    EvalContext ctx = characterContext(rig_, filePath_.toStdString());
    if (!rig_) ctx.defaultOrigin = meshCentre_;
    ctx.frame = currentFrame_;
    return ctx;
}

Evaluated DocumentSession::evaluateNow() const { return evaluate(document_, evalContext()); }

void DocumentSession::setCurrentFrame(double frame) {
    if (frame == currentFrame_) return;
    currentFrame_ = frame;
    touch();
    if (!pending_.empty()) {
        pending_.clear();
        emit pendingChanged();
    }
    emit currentFrameChanged(frame);
}

void DocumentSession::setViewEye(std::optional<glm::dvec3> eye) {
    if (eye == viewEye_) return;
    viewEye_ = eye;
    touch();
    emit viewEyeChanged();
}

void DocumentSession::setPoseDrag(std::optional<PoseDrag> drag) {
    if (drag == poseDrag_) return;
    poseDrag_ = std::move(drag);
    touch();
    if (poseDrag_) {
        interactionActive_ = true;
        settle_.start();
    }
    emit poseDragChanged();
}

void DocumentSession::setPendingValue(const std::string& owner, const std::string& channel, double value) {
    pending_[{owner, channel}] = value;
    touch();
    emit pendingChanged();
}

void DocumentSession::clearPending() {
    if (pending_.empty()) return;
    pending_.clear();
    touch();
    emit pendingChanged();
}

bool DocumentSession::commitPending(const std::string& owner, const std::string& channel) {
    const auto it = pending_.find({owner, channel});
    if (it == pending_.end()) return false;
    const double value = it->second;
    const double frame = currentFrame_;
    pending_.erase(it);
    touch();
    emit pendingChanged();
    edit(QStringLiteral("Set key %1").arg(QString::fromStdString(channel)),
         [&](Document& d) { d.setKey(owner, channel, frame, value); });
    return true;
}

DocumentSession::AtFrame DocumentSession::setChannelsAtFrame(const QString& text, const std::string& owner,
                                                             const std::vector<std::pair<std::string, double>>& values,
                                                             std::uint64_t interaction,
                                                             const std::function<void(Document&)>& alsoDo) {
    const double frame = currentFrame_;
    const std::optional<glm::dvec3> origin = evalContext().defaultOrigin;
    AtFrame r;
    std::vector<std::pair<std::string, std::optional<double>>> pending;
    edit(
        text,
        [&](Document& d) {
            r = {};
            pending.clear();
            if (alsoDo) alsoDo(d);
            std::vector<std::pair<std::string, double>> statics;
            for (const auto& [channel, value] : values) {
                const std::string name = d.canonicalChannel(owner, channel);
                const Curve* c = d.curve(owner, name);
                if (c && c->findKey(frame)) {
                    d.setKey(owner, name, frame, value);
                    r.keyed.push_back(name);
                } else if (c) {
                    // Back to the curve's own value: nothing is pending any more.
                    pending.emplace_back(name, c->evaluate(frame) == value ? std::nullopt : std::optional(value));
                    if (pending.back().second) r.pending.push_back(name);
                } else {
                    statics.emplace_back(name, value);
                    r.set.push_back(name);
                }
            }
            d.setStaticValues(owner, statics, origin);
        },
        interaction);
    // After the edit: an edit of the document drops the pending values.
    for (const auto& [name, value] : pending) {
        if (value) {
            setPendingValue(owner, name, *value);
        } else if (pending_.erase({owner, name}) != 0) {
            touch();
            emit pendingChanged();
        }
    }
    return r;
}

std::optional<Shape> DocumentSession::displayedShape(const std::string& node) const {
    if (!document_.findNode(node)) return std::nullopt;
    bool pendingHere = false;
    for (const auto& [key, value] : pending_) pendingHere = pendingHere || key.first == node;
    return pendingHere ? displayedDocument().shapeAt(node, currentFrame_) : document_.shapeAt(node, currentFrame_);
}

Document DocumentSession::displayedDocument() const {
    if (pending_.empty()) return document_;
    Document d = document_;
    for (const auto& [key, value] : pending_) {
        try {
            d.setKey(key.first, key.second, currentFrame_, value);
        } catch (const InputError&) {
            // a value the channel refuses is not shown
        }
    }
    return d;
}

std::shared_ptr<const Evaluated> DocumentSession::displayed() const {
    if (cachedRevision_ != revision_) {
        cached_.reset();
        cachedError_ = nullptr;
        cachedRevision_ = revision_;
        ++evaluations_;
        try {
            auto ev = std::make_shared<Evaluated>(pending_.empty() ? evaluate(document_, evalContext())
                                                                   : evaluate(displayedDocument(), evalContext()));
            if (viewEye_) ev->scene.eye = *viewEye_;
            if (poseDrag_) {
                for (LayerSpec& l : ev->sphere.layers) {
                    if (l.name != poseDrag_->layer) continue;
                    // A translate after the layer's operations moves everything it draws; past
                    // the operations' limit, its shape moves instead (the same without operations).
                    if (l.ops.size() < limits::kMaxLayerOps) {
                        LayerOp move;
                        move.kind = LayerOpKind::Translate;
                        move.offset = poseDrag_->shift;
                        move.node = l.name;
                        l.ops.push_back(move);
                    } else {
                        for (Outline& o : l.shape.outlines)
                            for (ControlPoint& cp : o.points) cp.uv += poseDrag_->shift;
                    }
                }
            }
            cached_ = std::move(ev);
        } catch (...) {
            cachedError_ = std::current_exception();
        }
    }
    if (cachedError_) std::rethrow_exception(cachedError_);
    return cached_;
}

std::optional<DocumentSession::ViewShotDifference> DocumentSession::viewShotDifference(const Evaluated& ev) {
    for (const LayerSpec& layer : ev.sphere.layers) {
        const Offset shot = computeOffset(layer.motion, ev.sceneState.eye, ev.scene.light, ev.sphere.origin);
        const Offset view = computeOffset(layer.motion, ev.scene.eye, ev.scene.light, ev.sphere.origin);
        constexpr double kTolerance = 1e-5;
        if (std::abs(std::remainder(view.du - shot.du, 1.0)) > kTolerance || std::abs(view.dv - shot.dv) > kTolerance)
            return ViewShotDifference{layer.name, view, shot};
    }
    return std::nullopt;
}

std::optional<DocumentSession::ViewShotDifference> DocumentSession::viewShotDifference() const {
    if (!viewEye_) return std::nullopt;
    try {
        return viewShotDifference(*displayed());
    } catch (const std::exception&) {
        return std::nullopt;   // a document that doesn't evaluate shows its error elsewhere
    }
}

void DocumentSession::setCurrentNode(const QString& id) {
    if (id == currentNode_) return;
    currentNode_ = id;
    emit currentNodeChanged(id);
}

}  // namespace glint::ui
