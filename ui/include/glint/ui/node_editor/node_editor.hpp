#pragma once
// The node editor: a QGraphicsView over the document graph of a DocumentSession.
//
// The scene mirrors the core Document (it is rebuilt from it after every change) and
// never changes the document itself: every user action — add, delete, connect,
// disconnect, reconnect, move, rename, paste, duplicate — is one DocumentSession::edit,
// so it is checked by the core operations (typed ports, no cycles, valid ids) and is one
// undo step. Selecting a node makes it the session's current node (the inspector and the
// UV canvas follow it). Nodes the document can't evaluate are marked red with the reason
// in their tooltip and in the editor's problem bar.
//
// Mouse: drag from a port to draw a wire (compatible ports light up, incompatible ones
// are dimmed and a refused target is crossed out, with the reason in the status line);
// drag a wire's end (or an input port that has a wire) to reconnect it, drop it on empty
// canvas to disconnect; left-drag on empty canvas box-selects; middle-drag or
// Alt+left-drag pans; the wheel zooms. Right-click or Tab opens the node search popup.
// Keys: Delete, Ctrl+C / Ctrl+X / Ctrl+V, Ctrl+D (duplicate), F (frame selected),
// A or Home (frame all), F2 (rename), Ctrl+A (select all).
//
// Copy puts the selected nodes on the clipboard as preset JSON (mime type
// kClipboardMime, and as text), so nodes can be pasted into another document or another
// Glint process.

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include <QFrame>
#include <QPointF>
#include <QPointer>
#include <QString>
#include <QStringList>
#include <QWidget>

#include "glint/error.hpp"
#include "glint/graph/document.hpp"
#include "glint/graph/document_diff.hpp"

class QGraphicsScene;
class QGraphicsView;
class QGraphicsPathItem;
class QLabel;
class QLineEdit;
class QTreeWidget;

namespace glint::ui {

class DocumentSession;

namespace node_editor {
class NodeItem;
class WireItem;
class NodeGraphView;
struct PortRef;
}  // namespace node_editor

// The "add node" popup: a search field over the registry's node types, grouped by
// category. Enter (or a click) picks the highlighted type.
class NodeSearchPopup : public QFrame {
    Q_OBJECT
public:
    explicit NodeSearchPopup(const NodeTypeRegistry& registry, QWidget* parent = nullptr);

    QLineEdit* searchField() const { return search_; }
    QTreeWidget* typeList() const { return list_; }
    // The type names left by the filter, in the order shown.
    QStringList visibleTypes() const;
    QString currentType() const;

signals:
    void typeChosen(const QString& type);

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    void applyFilter(const QString& text);
    void chooseCurrent();

    QLineEdit* search_;
    QTreeWidget* list_;
};

class NodeEditor : public QWidget {
    Q_OBJECT
public:
    static constexpr const char* kClipboardMime = "application/x-glint-nodes+json";

    explicit NodeEditor(DocumentSession& session, QWidget* parent = nullptr);
    ~NodeEditor() override;

    QGraphicsView* view() const;
    QGraphicsScene* scene() const { return scene_; }
    DocumentSession& session() const { return session_; }

    // --- actions (also what the mouse and keys do) ---------------------------------------
    // Opens the search popup at a point of the view; the chosen type is added there.
    // `atCursor`: the node goes where the search was opened (right-click, Tab over the
    // canvas); otherwise next to what it follows (the layer it is inserted after, below the
    // last layer for a highlight), never on top of another node.
    void openSearch(const QPoint& viewPos, bool atCursor = true);
    NodeSearchPopup* searchPopup() const { return popup_.data(); }   // null when closed
    // Adds a node of `type` with its top-left near `scenePos` (snapped); returns its id, or
    // an empty string when refused (statusMessage() says why). Selects it.
    QString addNode(const QString& type, const QPointF& scenePos, bool atCursor = true);
    // Connect / disconnect one wire; false (and a status message) when refused.
    bool connectPorts(const Connection& c);
    bool disconnectPorts(const Connection& c);
    bool renameNode(const QString& from, const QString& to);
    void deleteSelection();
    void copySelection();
    void cutSelection();
    // Pastes the clipboard's nodes; near the mouse when it is over the view, else offset
    // from where they were copied. Returns the new ids (selected).
    QStringList paste();
    QStringList duplicateSelection();
    void frameSelected();
    void frameAll();
    void setSnapping(bool on);
    bool snapping() const { return snapping_; }

    // --- state ------------------------------------------------------------------------
    QStringList selectedNodes() const;
    void selectNodes(const QStringList& ids);
    // The node's top-left in the scene; a port's centre in view (viewport) coordinates.
    QPointF nodeScenePos(const QString& id) const;
    QPoint portViewPos(const QString& node, const QString& port, bool output) const;
    // The evaluation problem shown on a node; empty when none.
    QString nodeProblem(const QString& id) const;
    // The last refusal or hint ("can't connect ...: ..."), shown under the canvas.
    QString statusMessage() const { return status_; }
    // The problems of a preset that failed to load (shown in the problem bar until the
    // next document is opened); each names the node by its JSON path and id.
    void showLoadProblems(const std::vector<Diagnostic>& problems);
    QString problemText() const;
    QSize sizeHint() const override { return {640, 320}; }

    // How many times the items and wires were rebuilt from the document (tests).
    int fullRebuilds() const { return fullRebuilds_; }

signals:
    void statusMessageChanged(const QString& message);

private:
    friend class node_editor::NodeGraphView;
    struct WireDrag;

    void rebuild();
    // After an edit: a full rebuild when nodes or connections changed, else only the moved
    // items and their wires, and the problem marks when the highlight's inputs changed.
    void onDocumentEdited(const DocumentChange& change);
    void updateProblems();
    void placeProblemLabel();
    void onSceneSelectionChanged();
    void onCurrentNodeChanged(const QString& id);
    void setStatus(const QString& message);
    bool tryEdit(const QString& text, const std::function<void(Document&)>& fn);
    node_editor::NodeItem* itemOf(const QString& id) const;
    std::optional<node_editor::PortRef> portAt(const QPointF& scenePos) const;
    QPointF portScenePos(const node_editor::PortRef& port) const;
    QPointF placeFor(const QPointF& scenePos) const;
    // The nearest free place at or below `p` for a node `height` high (scene units).
    QPointF freePlace(QPointF p, double height) const;
    // The positions the items show now, for the nodes that have none in the document
    // (auto layout); an edit that places nodes writes them, so nothing else jumps.
    std::vector<std::pair<std::string, glm::dvec2>> unplacedPositions() const;
    void updateWireEnds();

    // Wire dragging, called by the view.
    bool beginWireDrag(const QPointF& scenePos, Qt::KeyboardModifiers modifiers);
    void moveWireDrag(const QPointF& scenePos);
    void endWireDrag(const QPointF& scenePos);
    bool wireDragging() const;
    // Writes the positions of the nodes the user moved (one undo step).
    void commitMoves();
    void showContextMenu(const QPoint& viewPos);
    // Asks for a new id of the current node (a small dialog).
    void promptRename();

    DocumentSession& session_;
    QGraphicsScene* scene_;
    node_editor::NodeGraphView* view_;
    QTreeWidget* palette_;
    QLabel* statusLabel_;
    QLabel* problemLabel_;
    QPointer<NodeSearchPopup> popup_;
    QPointF popupScenePos_;
    bool popupAtCursor_ = true;
    std::vector<node_editor::NodeItem*> nodes_;
    std::vector<node_editor::WireItem*> wires_;
    std::unique_ptr<WireDrag> drag_;
    QString status_;
    QStringList loadProblems_;
    bool syncing_ = false;
    int fullRebuilds_ = 0;
    bool snapping_ = true;
};

}  // namespace glint::ui
