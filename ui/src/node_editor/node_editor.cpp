#include "glint/ui/node_editor/node_editor.hpp"

#include <algorithm>
#include <map>
#include <regex>

#include <QApplication>
#include <QCheckBox>
#include <QClipboard>
#include <QGraphicsPathItem>
#include <QGraphicsScene>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QInputDialog>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMimeData>
#include <QSplitter>
#include <QToolButton>
#include <QToolTip>
#include <QTreeWidget>
#include <QVBoxLayout>

#include "glint/graph/edit_ops.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/preset.hpp"
#include "glint/ui/document/document_helpers.hpp"
#include "glint/ui/document/document_session.hpp"
#include "node_editor/node_graph_view.hpp"
#include "node_editor/node_items.hpp"

namespace glint::ui {

using node_editor::kGrid;
using node_editor::NodeItem;
using node_editor::PortHint;
using node_editor::PortRef;
using node_editor::WireItem;

namespace {

const char* const kPaletteMime = "application/x-glint-node-type";

QString qs(const std::string& s) { return QString::fromStdString(s); }

QString typeLabel(const NodeTypeRegistry& registry, const QString& type) {
    const NodeType* t = registry.find(type.toStdString());
    if (!t) return type;
    return qs(t->displayName.empty() ? t->name : t->displayName);
}

// Positions of the nodes without one: columns by depth (longest chain of inputs), rows in
// document order.
std::map<std::string, QPointF> autoLayout(const Document& doc) {
    std::map<std::string, int> depth;
    for (const Node& n : doc.nodes()) depth[n.id] = 0;
    for (std::size_t pass = 0; pass < doc.nodes().size(); ++pass) {
        bool changed = false;
        for (const Connection& c : doc.connections()) {
            const int d = depth[c.fromNode] + 1;
            if (d > depth[c.toNode]) {
                depth[c.toNode] = d;
                changed = true;
            }
        }
        if (!changed) break;
    }
    std::map<int, int> rows;
    std::map<std::string, QPointF> out;
    for (const Node& n : doc.nodes()) {
        const int col = depth[n.id];
        const int row = rows[col]++;
        out[n.id] = QPointF(col * 260.0, row * 120.0);
    }
    return out;
}

// The node a diagnostic is about: "nodes[3]..." (preset and evaluation paths) or "id..."
// (edit refusals).
QString nodeOfWhere(const Document& doc, const std::string& where) {
    static const std::regex indexed(R"(^nodes\[(\d+)\])");
    std::smatch m;
    if (std::regex_search(where, m, indexed)) {
        const auto i = std::stoul(m[1].str());
        if (i < doc.nodes().size()) return qs(doc.nodes()[i].id);
        return {};
    }
    const auto end = where.find_first_of(".[");
    const std::string head = where.substr(0, end);
    if (!head.empty() && doc.findNode(head)) return qs(head);
    return {};
}

// The distance from `p` to a wire's curve (sampled).
double distanceToPath(const QPainterPath& path, const QPointF& p) {
    double best = 1e300;
    for (int i = 0; i <= 64; ++i) best = std::min(best, QLineF(p, path.pointAtPercent(i / 64.0)).length());
    return best;
}

Connection makeConnection(const PortRef& fixed, const PortRef& other) {
    if (fixed.output) {
        return {fixed.node.toStdString(), fixed.port.toStdString(), other.node.toStdString(), other.port.toStdString()};
    }
    return {other.node.toStdString(), other.port.toStdString(), fixed.node.toStdString(), fixed.port.toStdString()};
}

QString describe(const Connection& c) {
    return QStringLiteral("%1.%2 \u2192 %3.%4").arg(qs(c.fromNode), qs(c.fromPort), qs(c.toNode), qs(c.toPort));
}

QString firstMessage(const InputError& e) {
    if (e.diagnostics().empty()) return QString::fromUtf8(e.what());
    return qs(e.diagnostics().front().message);
}

// The palette: node types by category; drag one into the canvas, or double-click it.
class PaletteTree : public QTreeWidget {
public:
    using QTreeWidget::QTreeWidget;

protected:
    QStringList mimeTypes() const override { return {QString::fromLatin1(kPaletteMime)}; }
    QMimeData* mimeData(const QList<QTreeWidgetItem*>& items) const override {
        if (items.isEmpty()) return nullptr;
        const QString type = items.front()->data(0, Qt::UserRole).toString();
        if (type.isEmpty()) return nullptr;
        auto* mime = new QMimeData;
        mime->setData(QString::fromLatin1(kPaletteMime), type.toUtf8());
        return mime;
    }
};

// Fills a tree with the registry's types grouped by category (categories in first-seen order).
void fillTypeTree(QTreeWidget* tree, const NodeTypeRegistry& registry) {
    tree->clear();
    std::map<QString, QTreeWidgetItem*> categories;
    for (const NodeType& t : registry.types()) {
        const QString category = t.category.empty() ? QStringLiteral("Other") : qs(t.category);
        QTreeWidgetItem*& cat = categories[category];
        if (!cat) {
            cat = new QTreeWidgetItem(tree, {category});
            QFont f = cat->font(0);
            f.setBold(true);
            cat->setFont(0, f);
            cat->setFlags(Qt::ItemIsEnabled);
            cat->setForeground(0, node_editor::categoryColor(category).lighter(170));
        }
        auto* item = new QTreeWidgetItem(cat, {qs(t.displayName.empty() ? t.name : t.displayName)});
        item->setData(0, Qt::UserRole, qs(t.name));
        item->setToolTip(0, QStringLiteral("%1 (%2)\n%3").arg(qs(t.name), category, qs(t.description)));
        item->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable | Qt::ItemIsDragEnabled);
    }
    tree->expandAll();
}

}  // namespace

// --- search popup ------------------------------------------------------------------------

NodeSearchPopup::NodeSearchPopup(const NodeTypeRegistry& registry, QWidget* parent)
    : QFrame(parent, Qt::Popup), search_(new QLineEdit(this)), list_(new QTreeWidget(this)) {
    setAttribute(Qt::WA_DeleteOnClose);
    setFrameShape(QFrame::StyledPanel);
    setObjectName(QStringLiteral("nodeSearchPopup"));
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(4, 4, 4, 4);
    layout->setSpacing(4);
    search_->setPlaceholderText(tr("Add node: type to search"));
    search_->setClearButtonEnabled(true);
    list_->setHeaderHidden(true);
    list_->setRootIsDecorated(false);
    list_->setIndentation(12);
    fillTypeTree(list_, registry);
    layout->addWidget(search_);
    layout->addWidget(list_);
    resize(240, 260);
    search_->installEventFilter(this);
    connect(search_, &QLineEdit::textChanged, this, &NodeSearchPopup::applyFilter);
    connect(search_, &QLineEdit::returnPressed, this, &NodeSearchPopup::chooseCurrent);
    connect(list_, &QTreeWidget::itemActivated, this, [this](QTreeWidgetItem* item) {
        if (!item->data(0, Qt::UserRole).toString().isEmpty()) {
            list_->setCurrentItem(item);
            chooseCurrent();
        }
    });
    connect(list_, &QTreeWidget::itemClicked, this, [this](QTreeWidgetItem* item) {
        if (!item->data(0, Qt::UserRole).toString().isEmpty()) {
            list_->setCurrentItem(item);
            chooseCurrent();
        }
    });
    applyFilter({});
    search_->setFocus();
}

QStringList NodeSearchPopup::visibleTypes() const {
    QStringList out;
    for (int i = 0; i < list_->topLevelItemCount(); ++i) {
        QTreeWidgetItem* cat = list_->topLevelItem(i);
        if (cat->isHidden()) continue;
        for (int j = 0; j < cat->childCount(); ++j)
            if (!cat->child(j)->isHidden()) out << cat->child(j)->data(0, Qt::UserRole).toString();
    }
    return out;
}

QString NodeSearchPopup::currentType() const {
    QTreeWidgetItem* item = list_->currentItem();
    return item && !item->isHidden() ? item->data(0, Qt::UserRole).toString() : QString();
}

void NodeSearchPopup::applyFilter(const QString& text) {
    const QString needle = text.trimmed();
    QTreeWidgetItem* first = nullptr;
    for (int i = 0; i < list_->topLevelItemCount(); ++i) {
        QTreeWidgetItem* cat = list_->topLevelItem(i);
        const bool catMatches = !needle.isEmpty() && cat->text(0).contains(needle, Qt::CaseInsensitive);
        bool any = false;
        for (int j = 0; j < cat->childCount(); ++j) {
            QTreeWidgetItem* item = cat->child(j);
            const bool match = needle.isEmpty() || catMatches || item->text(0).contains(needle, Qt::CaseInsensitive) ||
                               item->data(0, Qt::UserRole).toString().contains(needle, Qt::CaseInsensitive);
            item->setHidden(!match);
            if (match && !first) first = item;
            any = any || match;
        }
        cat->setHidden(!any);
    }
    if (first) list_->setCurrentItem(first);
}

void NodeSearchPopup::chooseCurrent() {
    const QString type = currentType();
    if (type.isEmpty()) return;
    emit typeChosen(type);
    close();
}

bool NodeSearchPopup::eventFilter(QObject* watched, QEvent* event) {
    if (watched == search_ && event->type() == QEvent::KeyPress) {
        auto* k = static_cast<QKeyEvent*>(event);
        if (k->key() == Qt::Key_Down || k->key() == Qt::Key_Up) {
            const QStringList types = visibleTypes();
            if (types.isEmpty()) return true;
            qsizetype i = types.indexOf(currentType());
            i = k->key() == Qt::Key_Down ? std::min(i + 1, types.size() - 1) : std::max<qsizetype>(i - 1, 0);
            const auto found = list_->findItems(QStringLiteral("*"), Qt::MatchWildcard | Qt::MatchRecursive);
            for (QTreeWidgetItem* item : found)
                if (item->data(0, Qt::UserRole).toString() == types[i]) list_->setCurrentItem(item);
            return true;
        }
        if (k->key() == Qt::Key_Escape) {
            close();
            return true;
        }
    }
    return QFrame::eventFilter(watched, event);
}

// --- editor --------------------------------------------------------------------------

struct NodeEditor::WireDrag {
    PortRef fixed;
    std::optional<Connection> original;   // the wire being moved, if one was picked up
    Document doc;                         // the document without `original`
    QGraphicsPathItem* temp = nullptr;
    PortType type = PortType::Layer;
    std::optional<PortRef> target;
    QString refusal;
};

NodeEditor::NodeEditor(DocumentSession& session, QWidget* parent)
    : QWidget(parent), session_(session), scene_(new QGraphicsScene(this)) {
    setObjectName(QStringLiteral("nodeEditor"));
    scene_->setSceneRect(-20000.0, -20000.0, 40000.0, 40000.0);
    view_ = new node_editor::NodeGraphView(*this, scene_, this);
    view_->setObjectName(QStringLiteral("nodeEditorView"));

    palette_ = new PaletteTree(this);
    palette_->setObjectName(QStringLiteral("nodePalette"));
    palette_->setHeaderHidden(true);
    palette_->setRootIsDecorated(false);
    palette_->setIndentation(10);
    palette_->setDragEnabled(true);
    palette_->setDragDropMode(QAbstractItemView::DragOnly);
    fillTypeTree(palette_, session_.document().registry());
    connect(palette_, &QTreeWidget::itemDoubleClicked, this, [this](QTreeWidgetItem* item) {
        const QString type = item->data(0, Qt::UserRole).toString();
        if (!type.isEmpty()) addNode(type, view_->mapToScene(view_->viewport()->rect().center()));
    });

    auto* toolbar = new QHBoxLayout;
    toolbar->setContentsMargins(4, 2, 4, 2);
    auto button = [&](const QString& text, const QString& tip, auto slot) {
        auto* b = new QToolButton(this);
        b->setText(text);
        b->setToolTip(tip);
        b->setAutoRaise(true);
        connect(b, &QToolButton::clicked, this, slot);
        toolbar->addWidget(b);
        return b;
    };
    button(tr("+ Add node"), tr("Search the node types (Tab or right-click in the canvas)"),
           [this] { openSearch(view_->viewport()->rect().center(), false); });
    button(tr("Frame all"), tr("Show every node (A)"), [this] { frameAll(); });
    button(tr("Frame selected"), tr("Show the selected nodes (F)"), [this] { frameSelected(); });
    auto* snap = new QCheckBox(tr("Snap"), this);
    snap->setChecked(true);
    snap->setToolTip(tr("Snap node positions to the grid"));
    connect(snap, &QCheckBox::toggled, this, &NodeEditor::setSnapping);
    toolbar->addWidget(snap);
    toolbar->addStretch(1);

    statusLabel_ = new QLabel(this);
    statusLabel_->setObjectName(QStringLiteral("nodeEditorStatus"));
    statusLabel_->setMinimumHeight(statusLabel_->fontMetrics().height() + 4);
    problemLabel_ = new QLabel(view_->viewport());   // drawn over the canvas: no layout jumps
    problemLabel_->setObjectName(QStringLiteral("nodeEditorProblems"));
    problemLabel_->setWordWrap(true);
    problemLabel_->setStyleSheet(
        QStringLiteral("QLabel { background: rgba(90, 30, 30, 220); color: #ffd8d8; padding: 3px; border-radius: 3px; }"));
    problemLabel_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    problemLabel_->hide();

    auto* splitter = new QSplitter(Qt::Horizontal, this);
    splitter->addWidget(palette_);
    splitter->addWidget(view_);
    splitter->setStretchFactor(0, 0);
    splitter->setStretchFactor(1, 1);
    splitter->setSizes({110, 10000});

    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(0);
    layout->addLayout(toolbar);
    layout->addWidget(splitter, 1);
    layout->addWidget(statusLabel_);

    connect(scene_, &QGraphicsScene::selectionChanged, this, &NodeEditor::onSceneSelectionChanged);
    connect(&session_, &DocumentSession::documentEdited, this, &NodeEditor::onDocumentEdited);
    connect(&session_, &DocumentSession::historyMoved, this, [this] { setStatus(QString()); });   // "Connected …" may be undone
    connect(&session_, &DocumentSession::currentNodeChanged, this, &NodeEditor::onCurrentNodeChanged);
    connect(&session_, &DocumentSession::currentFrameChanged, this, &NodeEditor::updateProblems);
    connect(&session_, &DocumentSession::meshChanged, this, &NodeEditor::updateProblems);
    rebuild();
    frameAll();
}

NodeEditor::~NodeEditor() {
    // Items go with the scene; make sure no callbacks reach this half-destroyed editor.
    syncing_ = true;
    for (NodeItem* item : nodes_) item->onMoved = nullptr;
    disconnect(scene_, nullptr, this, nullptr);
}

QGraphicsView* NodeEditor::view() const { return view_; }

NodeItem* NodeEditor::itemOf(const QString& id) const {
    for (NodeItem* item : nodes_)
        if (item->id() == id) return item;
    return nullptr;
}

std::optional<PortRef> NodeEditor::portAt(const QPointF& scenePos) const {
    // Topmost node first.
    for (QGraphicsItem* item : scene_->items(QRectF(scenePos - QPointF(12, 12), QSizeF(24, 24)))) {
        if (item->type() != NodeItem::Type) continue;
        if (auto p = static_cast<NodeItem*>(item)->portAt(scenePos)) return p;
    }
    return std::nullopt;
}

QPointF NodeEditor::portScenePos(const PortRef& port) const {
    NodeItem* item = itemOf(port.node);
    return item ? item->mapToScene(item->portPos(port.port, port.output)) : QPointF();
}

QPointF NodeEditor::placeFor(const QPointF& scenePos) const {
    QPointF p = scenePos - QPointF(node_editor::kNodeWidth / 2.0, node_editor::kTitleHeight / 2.0);
    if (snapping_) p = QPointF(std::round(p.x() / kGrid) * kGrid, std::round(p.y() / kGrid) * kGrid);
    return p;
}

std::vector<std::pair<std::string, glm::dvec2>> NodeEditor::unplacedPositions() const {
    std::vector<std::pair<std::string, glm::dvec2>> out;
    for (const Node& n : session_.document().nodes()) {
        if (n.position) continue;
        if (NodeItem* item = itemOf(qs(n.id))) out.emplace_back(n.id, glm::dvec2(item->pos().x(), item->pos().y()));
    }
    return out;
}

void NodeEditor::setStatus(const QString& message) {
    status_ = message;
    statusLabel_->setText(message);
    emit statusMessageChanged(message);
}

bool NodeEditor::tryEdit(const QString& text, const std::function<void(Document&)>& fn) {
    try {
        session_.edit(text, fn);
        return true;
    } catch (const InputError& e) {
        setStatus(tr("%1 refused: %2").arg(text, firstMessage(e)));
        return false;
    }
}

void NodeEditor::onDocumentEdited(const DocumentChange& change) {
    if (change.structure || change.context) {
        rebuild();
        return;
    }
    // The same nodes and wires: items show no parameter, so only positions can differ.
    const Document& doc = session_.document();
    bool moved = false;
    for (const std::string& id : change.moved) {
        const Node* n = doc.findNode(id);
        NodeItem* item = itemOf(qs(id));
        if (!n || !item || !n->position) {   // back to the automatic layout
            rebuild();
            return;
        }
        const QPointF p(n->position->x, n->position->y);
        if (item->pos() == p) continue;   // moved here by the user's drag already
        syncing_ = true;
        item->onMoved = nullptr;
        item->snapping = false;
        item->setPos(p);
        item->snapping = snapping_;
        item->onMoved = [this] { updateWireEnds(); };
        syncing_ = false;
        moved = true;
    }
    if (moved) updateWireEnds();
    if (change.changesHighlight()) updateProblems();
}

void NodeEditor::rebuild() {
    ++fullRebuilds_;
    if (drag_) {
        if (drag_->temp) {
            scene_->removeItem(drag_->temp);
            delete drag_->temp;
        }
        drag_.reset();
    }
    syncing_ = true;
    const Document& doc = session_.document();
    const auto layout = autoLayout(doc);

    const bool hadNodes = !nodes_.empty();
    std::vector<NodeItem*> kept;
    bool anyKept = false;
    for (const Node& n : doc.nodes()) {
        const QString id = qs(n.id);
        NodeItem* item = itemOf(id);
        if (!item) {
            item = new NodeItem(n, doc.typeOf(n.id));
            scene_->addItem(item);
        } else {
            item->setNode(n, doc.typeOf(n.id));
            anyKept = true;
        }
        const QPointF p = n.position ? QPointF(n.position->x, n.position->y) : layout.at(n.id);
        item->onMoved = nullptr;
        item->snapping = false;
        if (item->pos() != p) item->setPos(p);
        item->snapping = snapping_;
        item->onMoved = [this] { updateWireEnds(); };
        kept.push_back(item);
    }
    for (NodeItem* item : nodes_) {
        if (std::find(kept.begin(), kept.end(), item) == kept.end()) {
            scene_->removeItem(item);
            delete item;
        }
    }
    nodes_ = std::move(kept);

    std::vector<Connection> selectedWires;
    for (WireItem* w : wires_) {
        if (w->isSelected()) selectedWires.push_back(w->connection());
        scene_->removeItem(w);
        delete w;
    }
    wires_.clear();
    for (const Connection& c : doc.connections()) {
        NodeItem* from = itemOf(qs(c.fromNode));
        if (!from || !itemOf(qs(c.toNode))) continue;
        auto* w = new WireItem(c, from->portType(qs(c.fromPort), true).value_or(PortType::Layer));
        scene_->addItem(w);
        if (std::find(selectedWires.begin(), selectedWires.end(), c) != selectedWires.end()) w->setSelected(true);
        wires_.push_back(w);
    }
    updateWireEnds();

    // The current node is the selected one.
    if (NodeItem* current = itemOf(session_.currentNode()); current && !current->isSelected()) {
        scene_->clearSelection();
        current->setSelected(true);
    }
    syncing_ = false;
    updateProblems();
    // Another document (nothing in common with the one shown; not just a first node
    // added to an empty one): show all of it.
    if (!anyKept && (hadNodes || nodes_.size() > 1)) view_->autoFrame = true;
    if (view_->autoFrame) {
        frameAll();
        view_->autoFrame = true;
    }
}

void NodeEditor::updateWireEnds() {
    for (WireItem* w : wires_) {
        const Connection& c = w->connection();
        w->setEnds(portScenePos({qs(c.fromNode), qs(c.fromPort), true}), portScenePos({qs(c.toNode), qs(c.toPort), false}));
    }
}

void NodeEditor::updateProblems() {
    const Document& doc = session_.document();
    std::map<QString, QStringList> byNode;
    QStringList lines = loadProblems_;
    std::vector<Diagnostic> problems;
    try {
        problems = checkEvaluable(doc, session_.evalContext());
    } catch (const InputError& e) {
        problems = e.diagnostics();
    }
    for (const Diagnostic& d : problems) {
        const QString node = nodeOfWhere(doc, d.where);
        if (!node.isEmpty()) byNode[node] << qs(d.message);
        lines << qs(d.message);
    }
    for (NodeItem* item : nodes_) {
        auto it = byNode.find(item->id());
        item->setProblem(it == byNode.end() ? QString() : it->second.join(QStringLiteral("\n")));
    }
    lines.removeDuplicates();
    problemLabel_->setText(lines.join(QLatin1Char('\n')));
    problemLabel_->setVisible(!lines.isEmpty());
    placeProblemLabel();
}

void NodeEditor::placeProblemLabel() {
    const QRect area = view_->viewport()->rect();
    problemLabel_->setMaximumWidth(std::max(80, area.width() - 8));
    problemLabel_->adjustSize();
    problemLabel_->move(4, area.height() - problemLabel_->height() - 4);
}

QString NodeEditor::problemText() const { return problemLabel_->isHidden() ? QString() : problemLabel_->text(); }

void NodeEditor::showLoadProblems(const std::vector<Diagnostic>& problems) {
    loadProblems_.clear();
    for (const Diagnostic& d : problems) loadProblems_ << qs(d.format());
    updateProblems();
}

QString NodeEditor::nodeProblem(const QString& id) const {
    NodeItem* item = itemOf(id);
    return item ? item->problem() : QString();
}

void NodeEditor::onSceneSelectionChanged() {
    if (syncing_) return;
    const QStringList ids = selectedNodes();
    if (ids.isEmpty()) {
        session_.setCurrentNode({});
    } else if (!ids.contains(session_.currentNode())) {
        session_.setCurrentNode(ids.front());
    }
}

void NodeEditor::onCurrentNodeChanged(const QString& id) {
    if (syncing_) return;
    NodeItem* item = itemOf(id);
    if (item && item->isSelected()) return;
    if (!item && selectedNodes().isEmpty()) return;
    syncing_ = true;
    scene_->clearSelection();
    if (item) {
        item->setSelected(true);
        view_->ensureVisible(item, 20, 20);
    }
    syncing_ = false;
}

QStringList NodeEditor::selectedNodes() const {
    QStringList out;
    for (const Node& n : session_.document().nodes()) {
        NodeItem* item = itemOf(qs(n.id));
        if (item && item->isSelected()) out << item->id();
    }
    return out;
}

void NodeEditor::selectNodes(const QStringList& ids) {
    scene_->clearSelection();
    for (const QString& id : ids)
        if (NodeItem* item = itemOf(id)) item->setSelected(true);
}

QPointF NodeEditor::nodeScenePos(const QString& id) const {
    NodeItem* item = itemOf(id);
    return item ? item->pos() : QPointF();
}

QPoint NodeEditor::portViewPos(const QString& node, const QString& port, bool output) const {
    return view_->mapFromScene(portScenePos({node, port, output}));
}

// --- actions -------------------------------------------------------------------------

void NodeEditor::openSearch(const QPoint& viewPos, bool atCursor) {
    view_->autoFrame = false;   // the user is placing things: keep the view still
    if (popup_) popup_->close();
    popupScenePos_ = view_->mapToScene(viewPos);
    popupAtCursor_ = atCursor;
    popup_ = new NodeSearchPopup(session_.document().registry(), this);
    connect(popup_, &NodeSearchPopup::typeChosen, this,
            [this](const QString& type) { addNode(type, popupScenePos_, popupAtCursor_); });
    popup_->move(view_->viewport()->mapToGlobal(viewPos));
    popup_->show();
    popup_->searchField()->setFocus();
}

QPointF NodeEditor::freePlace(QPointF p, double height) const {
    constexpr double kGap = 12.0;
    for (int tries = 0; tries < 200; ++tries) {
        const QRectF wanted(p.x() - kGap, p.y() - kGap, node_editor::kNodeWidth + 2.0 * kGap, height + 2.0 * kGap);
        bool clear = true;
        for (const Node& n : session_.document().nodes())
            if (NodeItem* item = itemOf(qs(n.id)); item && item->sceneBoundingRect().intersects(wanted)) {
                clear = false;
                p.setY(std::max(p.y() + kGrid, item->sceneBoundingRect().bottom() + kGap + 1.0));
                break;
            }
        if (clear) break;
    }
    if (snapping_) p = QPointF(std::round(p.x() / kGrid) * kGrid, std::ceil(p.y() / kGrid) * kGrid);
    return p;
}

QString NodeEditor::addNode(const QString& type, const QPointF& scenePos, bool atCursor) {
    const Document& doc = session_.document();
    const std::string id = doc.uniqueNodeId(type.toStdString());
    const NodeType* nodeType = doc.registry().find(type.toStdString());
    const bool highlight = type.toStdString() == node_types::kHighlight;
    // A new highlight starts from the current layer's motion weights, else following the
    // view (docs/studio.md, "Layers").
    const std::string from = session_.currentNode().toStdString();
    const bool operation = nodeType && isLayerOperation(*nodeType) && !from.empty() && doc.findNode(from) &&
                           doc.typeOf(from) && [&] {
                               for (const auto& port : doc.typeOf(from)->outputs)
                                   if (port.type == PortType::Layer) return true;
                               return false;
                           }();
    const std::optional<std::string> sphere = outputSphere(doc);
    // Where it goes: at the cursor when the search was opened there; else next to what it
    // follows (right of the layer it is inserted after; a highlight below the sphere's
    // last layer); in any case not over another node.
    QPointF p = placeFor(scenePos);
    if (!atCursor) {
        if (operation) {
            if (NodeItem* after = itemOf(qs(from))) p = after->pos() + QPointF(node_editor::kNodeWidth + 3.0 * kGrid, 0.0);
        } else if (highlight && sphere) {
            const auto layers = doc.inputsOf(*sphere, "layers");
            if (!layers.empty()) {
                if (const auto src = layerSourceOf(doc, layers.back().fromNode))
                    if (NodeItem* last = itemOf(qs(*src))) p = QPointF(last->pos().x(), last->sceneBoundingRect().bottom() + 2.0 * kGrid);
            } else if (NodeItem* s = itemOf(qs(*sphere))) {
                p = s->pos() - QPointF(node_editor::kNodeWidth + 3.0 * kGrid, 0.0);
            }
        }
    }
    const std::size_t rows = nodeType ? std::max<std::size_t>({nodeType->inputs.size(), nodeType->outputs.size(), 1u}) : 1u;
    p = freePlace(p, node_editor::kTitleHeight + static_cast<double>(rows) * node_editor::kPortRow + 8.0);
    const auto unplaced = unplacedPositions();
    std::string origin;
    bool inserted = false, wired = false;
    if (!tryEdit(tr("Add %1").arg(typeLabel(doc.registry(), type)), [&](Document& d) {
            for (const auto& [n, pos] : unplaced) d.setPosition(n, pos);
            d.addNode(id, type.toStdString(), glm::dvec2(p.x(), p.y()));
            if (highlight) {
                origin = initNewHighlight(d, id, from);
                // Wired on top of the sphere's layers, so that it shows on the hair at once.
                if (sphere) {
                    const Connection c{id, "layer", *sphere, "layers"};
                    if (!d.checkConnection(c)) {
                        d.connect(c);
                        wired = true;
                    }
                }
            }
            // An operation added with a layer selected goes into that layer's chain, its
            // pivot on the layer's shape (docs/operations.md).
            if (!from.empty() && !highlight) inserted = insertLayerOperation(d, id, from);
        })) {
        return {};
    }
    if (wired) setStatus(tr("Added %1 '%2' on top of the layers of '%3'").arg(typeLabel(session_.document().registry(), type), qs(id), qs(*sphere)));
    if (!origin.empty()) session_.setLayerNote(qs(id), tr("New layer: %1").arg(qs(origin)));
    selectNodes({qs(id)});
    if (wired) {
        // said above
    } else if (inserted) {
        setStatus(tr("Added %1 '%2' after '%3'").arg(typeLabel(session_.document().registry(), type), qs(id), qs(from)));
    } else {
        setStatus(tr("Added %1 '%2'").arg(typeLabel(session_.document().registry(), type), qs(id)));
    }
    return qs(id);
}

bool NodeEditor::connectPorts(const Connection& c) {
    if (auto why = session_.document().checkConnection(c)) {
        setStatus(tr("Can't connect %1: %2").arg(describe(c), qs(*why)));
        return false;
    }
    if (!tryEdit(tr("Connect"), [&](Document& d) { d.connect(c); })) return false;
    setStatus(tr("Connected %1").arg(describe(c)));
    return true;
}

bool NodeEditor::disconnectPorts(const Connection& c) {
    bool found = false;
    if (!tryEdit(tr("Disconnect"), [&](Document& d) { found = d.disconnect(c); })) return false;
    if (found) setStatus(tr("Disconnected %1").arg(describe(c)));
    return found;
}

bool NodeEditor::renameNode(const QString& from, const QString& to) {
    const bool wasCurrent = session_.currentNode() == from;
    if (auto why = checkRenameNode(session_.document(), from.toStdString(), to.toStdString())) {
        setStatus(tr("Can't rename '%1' to '%2': %3").arg(from, to, qs(*why)));
        return false;
    }
    if (!tryEdit(tr("Rename %1 to %2").arg(from, to),
                 [&](Document& d) { glint::renameNode(d, from.toStdString(), to.toStdString()); })) {
        return false;
    }
    if (wasCurrent) session_.setCurrentNode(to);
    selectNodes({to});
    return true;
}

void NodeEditor::promptRename() {
    QString id = session_.currentNode();
    if (id.isEmpty()) {
        const QStringList sel = selectedNodes();
        if (sel.isEmpty()) return;
        id = sel.front();
    }
    bool ok = false;
    const QString to = QInputDialog::getText(this, tr("Rename node"), tr("New id for '%1':").arg(id), QLineEdit::Normal,
                                             id, &ok);
    if (ok && to != id) renameNode(id, to.trimmed());
}

void NodeEditor::deleteSelection() {
    const QStringList ids = selectedNodes();
    std::vector<Connection> wires;
    for (WireItem* w : wires_) {
        const Connection& c = w->connection();
        if (w->isSelected() && !ids.contains(qs(c.fromNode)) && !ids.contains(qs(c.toNode))) wires.push_back(c);
    }
    if (ids.isEmpty() && wires.empty()) return;
    const QString text = ids.size() + static_cast<qsizetype>(wires.size()) == 1
                             ? (ids.isEmpty() ? tr("Delete wire") : tr("Delete %1").arg(ids.front()))
                             : tr("Delete %1 items").arg(ids.size() + static_cast<qsizetype>(wires.size()));
    if (tryEdit(text, [&](Document& d) {
            for (const Connection& c : wires) d.disconnect(c);
            for (const QString& id : ids) d.removeNode(id.toStdString());
        })) {
        setStatus(text);
    }
}

namespace {
// The nodes `ids` of `doc` as a document, each with the position its item shows.
Document extractWithPositions(const Document& doc, const QStringList& ids,
                              const std::function<QPointF(const QString&)>& posOf) {
    std::vector<std::string> list;
    for (const QString& id : ids) list.push_back(id.toStdString());
    Document part = extractNodes(doc, list);
    for (const Node& n : part.nodes()) {
        if (!n.position) {
            const QPointF p = posOf(qs(n.id));
            part.setPosition(n.id, glm::dvec2(p.x(), p.y()));
        }
    }
    return part;
}
}  // namespace

void NodeEditor::copySelection() {
    const QStringList ids = selectedNodes();
    if (ids.isEmpty()) return;
    const Document part = extractWithPositions(session_.document(), ids, [this](const QString& id) { return nodeScenePos(id); });
    const QByteArray json = QByteArray::fromStdString(presetToJson(part));
    auto* mime = new QMimeData;
    mime->setData(QString::fromLatin1(kClipboardMime), json);
    mime->setText(QString::fromUtf8(json));
    QApplication::clipboard()->setMimeData(mime);
    setStatus(tr("Copied %n node(s)", nullptr, static_cast<int>(ids.size())));
}

void NodeEditor::cutSelection() {
    copySelection();
    deleteSelection();
}

QStringList NodeEditor::paste() {
    const QMimeData* mime = QApplication::clipboard()->mimeData();
    QByteArray json;
    if (mime && mime->hasFormat(QString::fromLatin1(kClipboardMime))) json = mime->data(QString::fromLatin1(kClipboardMime));
    else if (mime && mime->hasText()) json = mime->text().toUtf8();
    if (json.trimmed().isEmpty()) {
        setStatus(tr("Nothing to paste"));
        return {};
    }
    Document part;
    try {
        part = presetFromJson(json.toStdString(), "clipboard", session_.document().registry());
    } catch (const InputError& e) {
        setStatus(tr("The clipboard holds no Glint nodes: %1").arg(firstMessage(e)));
        return {};
    }
    if (part.nodes().empty()) {
        setStatus(tr("Nothing to paste"));
        return {};
    }
    // Where: the copied layout's top-left goes under the mouse, else 40 units from where it was.
    glm::dvec2 topLeft(1e300);
    for (const Node& n : part.nodes())
        if (n.position) topLeft = glm::min(topLeft, *n.position);
    if (topLeft.x > 1e299) topLeft = glm::dvec2(0.0);
    glm::dvec2 offset(2.0 * kGrid, 2.0 * kGrid);
    const QPoint cursor = view_->viewport()->mapFromGlobal(QCursor::pos());
    if (view_->viewport()->rect().contains(cursor) && view_->underMouse()) {
        const QPointF p = placeFor(view_->mapToScene(cursor));
        offset = glm::dvec2(p.x(), p.y()) - topLeft;
    }
    std::vector<std::string> added;
    const auto unplaced = unplacedPositions();
    if (!tryEdit(tr("Paste"), [&](Document& d) {
            for (const auto& [n, pos] : unplaced) d.setPosition(n, pos);
            added = mergeNodes(d, part, offset);
        })) {
        return {};
    }
    QStringList ids;
    for (const auto& id : added) ids << qs(id);
    selectNodes(ids);
    setStatus(tr("Pasted %n node(s)", nullptr, static_cast<int>(ids.size())));
    return ids;
}

QStringList NodeEditor::duplicateSelection() {
    const QStringList sel = selectedNodes();
    if (sel.isEmpty()) return {};
    const Document part = extractWithPositions(session_.document(), sel, [this](const QString& id) { return nodeScenePos(id); });
    std::vector<std::string> added;
    const auto unplaced = unplacedPositions();
    if (!tryEdit(tr("Duplicate"), [&](Document& d) {
            for (const auto& [n, pos] : unplaced) d.setPosition(n, pos);
            added = mergeNodes(d, part, glm::dvec2(2.0 * kGrid, 2.0 * kGrid));
        })) {
        return {};
    }
    QStringList ids;
    for (const auto& id : added) ids << qs(id);
    selectNodes(ids);
    return ids;
}

void NodeEditor::frameSelected() {
    QRectF rect;
    for (NodeItem* item : nodes_)
        if (item->isSelected()) rect = rect.united(item->sceneBoundingRect());
    if (rect.isNull()) {
        frameAll();
        return;
    }
    view_->fitInView(rect.adjusted(-60, -60, 60, 60), Qt::KeepAspectRatio);
    if (view_->zoom() > 1.25) view_->setZoom(1.25, rect.center());
    view_->centerOn(rect.center());
}

void NodeEditor::frameAll() {
    QRectF rect;
    for (NodeItem* item : nodes_) rect = rect.united(item->sceneBoundingRect());
    if (rect.isNull()) rect = QRectF(-200, -150, 400, 300);
    view_->fitInView(rect.adjusted(-60, -60, 60, 60), Qt::KeepAspectRatio);
    if (view_->zoom() > 1.25) view_->setZoom(1.25, rect.center());
    view_->centerOn(rect.center());
}

void NodeEditor::setSnapping(bool on) {
    snapping_ = on;
    for (NodeItem* item : nodes_) item->snapping = on;
}

void NodeEditor::commitMoves() {
    const Document& doc = session_.document();
    const auto layout = autoLayout(doc);
    std::vector<std::pair<std::string, glm::dvec2>> moved;
    for (NodeItem* item : nodes_) {
        const Node* n = doc.findNode(item->id().toStdString());
        if (!n) continue;
        const QPointF stored = n->position ? QPointF(n->position->x, n->position->y) : layout.at(n->id);
        if (item->pos() != stored) moved.emplace_back(n->id, glm::dvec2(item->pos().x(), item->pos().y()));
    }
    if (moved.empty()) return;
    const auto unplaced = unplacedPositions();
    tryEdit(moved.size() == 1 ? tr("Move %1").arg(qs(moved.front().first)) : tr("Move %1 nodes").arg(moved.size()),
            [&](Document& d) {
                for (const auto& [n, pos] : unplaced) d.setPosition(n, pos);
                for (const auto& [n, pos] : moved) d.setPosition(n, pos);
            });
}

void NodeEditor::showContextMenu(const QPoint& viewPos) {
    const QPointF scenePos = view_->mapToScene(viewPos);
    NodeItem* node = nullptr;
    for (QGraphicsItem* item : scene_->items(scenePos)) {
        if (item->type() == NodeItem::Type) {
            node = static_cast<NodeItem*>(item);
            break;
        }
    }
    if (!node) {
        openSearch(viewPos);
        return;
    }
    if (!node->isSelected()) selectNodes({node->id()});
    QMenu menu(this);
    menu.addAction(tr("Rename\u2026 (F2)"), this, [this] { promptRename(); });
    menu.addAction(tr("Duplicate (Ctrl+D)"), this, [this] { duplicateSelection(); });
    menu.addAction(tr("Copy (Ctrl+C)"), this, [this] { copySelection(); });
    menu.addAction(tr("Delete (Del)"), this, [this] { deleteSelection(); });
    const NodeType* type = session_.document().typeOf(node->id().toStdString());
    if (type && (type->name == node_types::kGuideSphere || type->name == node_types::kToonShading)) {
        const std::string id = node->id().toStdString();
        menu.addSeparator();
        menu.addAction(tr("Use as output"), this, [this, id] {
            tryEdit(tr("Use %1 as output").arg(qs(id)), [&](Document& d) { d.output = id; });
        });
    }
    menu.exec(view_->viewport()->mapToGlobal(viewPos));
}

// --- wire dragging -------------------------------------------------------------------

bool NodeEditor::wireDragging() const { return drag_ != nullptr; }

bool NodeEditor::beginWireDrag(const QPointF& scenePos, Qt::KeyboardModifiers modifiers) {
    const Document& doc = session_.document();
    auto drag = std::make_unique<WireDrag>();
    if (auto port = portAt(scenePos)) {
        drag->fixed = *port;
        if (!port->output && !(modifiers & Qt::ControlModifier)) {
            // An input with a wire: pick up its (last) wire by this end.
            const auto existing = doc.inputsOf(port->node.toStdString(), port->port.toStdString());
            if (!existing.empty()) {
                drag->original = existing.back();
                drag->fixed = PortRef{qs(drag->original->fromNode), qs(drag->original->fromPort), true};
            }
        }
    } else {
        // Near the end of a wire: pick that end up.
        WireItem* best = nullptr;
        bool grabInput = false;
        double bestDist = 40.0 / std::max(0.2, view_->zoom());
        for (WireItem* w : wires_) {
            const double dIn = QLineF(scenePos, w->toPos()).length();
            const double dOut = QLineF(scenePos, w->fromPos()).length();
            if (std::min(dIn, dOut) < bestDist && distanceToPath(w->path(), scenePos) <= 8.0) {
                bestDist = std::min(dIn, dOut);
                best = w;
                grabInput = dIn <= dOut;
            }
        }
        if (!best) return false;
        const Connection& c = best->connection();
        drag->original = c;
        drag->fixed = grabInput ? PortRef{qs(c.fromNode), qs(c.fromPort), true} : PortRef{qs(c.toNode), qs(c.toPort), false};
    }
    drag->doc = doc;
    if (drag->original) drag->doc.disconnect(*drag->original);
    NodeItem* fixedItem = itemOf(drag->fixed.node);
    if (!fixedItem) return false;
    drag->type = fixedItem->portType(drag->fixed.port, drag->fixed.output).value_or(PortType::Layer);
    drag->temp = new QGraphicsPathItem;
    drag->temp->setZValue(3.0);
    scene_->addItem(drag->temp);
    if (drag->original) {
        for (WireItem* w : wires_)
            if (w->connection() == *drag->original) w->setVisible(false);
    }
    // Light up the ports this wire could go to; dim the others.
    for (NodeItem* item : nodes_) {
        std::vector<std::pair<PortRef, PortHint>> hints;
        for (const PortRef& p : item->ports(!drag->fixed.output)) {
            const bool ok = !drag->doc.checkConnection(makeConnection(drag->fixed, p)).has_value();
            hints.emplace_back(p, ok ? PortHint::Compatible : PortHint::Incompatible);
        }
        item->setPortHints(std::move(hints));
    }
    drag_ = std::move(drag);
    moveWireDrag(scenePos);
    return true;
}

void NodeEditor::moveWireDrag(const QPointF& scenePos) {
    if (!drag_) return;
    WireDrag& d = *drag_;
    // Restore the previous target's hint.
    if (d.target) {
        if (NodeItem* item = itemOf(d.target->node)) {
            std::vector<std::pair<PortRef, PortHint>> hints;
            for (const PortRef& p : item->ports(!d.fixed.output)) {
                const bool ok = !d.doc.checkConnection(makeConnection(d.fixed, p)).has_value();
                hints.emplace_back(p, ok ? PortHint::Compatible : PortHint::Incompatible);
            }
            item->setPortHints(std::move(hints));
        }
    }
    d.target.reset();
    d.refusal.clear();
    QPointF end = scenePos;
    if (auto port = portAt(scenePos); port && !(port->node == d.fixed.node && port->port == d.fixed.port &&
                                                port->output == d.fixed.output)) {
        d.target = port;
        end = portScenePos(*port);
        if (port->output == d.fixed.output) {
            d.refusal = port->output ? tr("connect an output to an input, not two outputs")
                                     : tr("connect an input to an output, not two inputs");
        } else if (auto why = d.doc.checkConnection(makeConnection(d.fixed, *port))) {
            d.refusal = qs(*why);
        }
        if (NodeItem* item = itemOf(port->node)) {
            std::vector<std::pair<PortRef, PortHint>> hints;
            for (const PortRef& p : item->ports(!d.fixed.output)) {
                PortHint h = d.doc.checkConnection(makeConnection(d.fixed, p)) ? PortHint::Incompatible : PortHint::Compatible;
                if (p == *port) h = d.refusal.isEmpty() ? PortHint::Target : PortHint::Refused;
                hints.emplace_back(p, h);
            }
            if (port->output == d.fixed.output) hints.emplace_back(*port, PortHint::Refused);
            item->setPortHints(std::move(hints));
        }
    }
    const QPointF start = portScenePos(d.fixed);
    d.temp->setPath(d.fixed.output ? WireItem::wirePath(start, end) : WireItem::wirePath(end, start));
    QPen pen(d.refusal.isEmpty() ? node_editor::portColor(d.type) : QColor(0xff, 0x50, 0x50), 2.5);
    pen.setStyle(d.target && d.refusal.isEmpty() ? Qt::SolidLine : Qt::DashLine);
    d.temp->setPen(pen);
    if (!d.refusal.isEmpty()) {
        const Connection c = makeConnection(d.fixed, *d.target);
        const QString text = tr("Can't connect %1: %2").arg(describe(c), d.refusal);
        setStatus(text);
        QToolTip::showText(view_->viewport()->mapToGlobal(view_->mapFromScene(scenePos)), text, view_);
    } else if (d.target) {
        setStatus(tr("Release to connect %1").arg(describe(makeConnection(d.fixed, *d.target))));
        QToolTip::hideText();
    } else {
        setStatus(d.original ? tr("Drop on a port to reconnect, or on the canvas to disconnect")
                             : tr("Drop on a highlighted port to connect"));
        QToolTip::hideText();
    }
}

void NodeEditor::endWireDrag(const QPointF& scenePos) {
    if (!drag_) return;
    moveWireDrag(scenePos);
    std::unique_ptr<WireDrag> d = std::move(drag_);
    scene_->removeItem(d->temp);
    delete d->temp;
    for (NodeItem* item : nodes_) item->clearPortHints();
    for (WireItem* w : wires_) w->setVisible(true);
    QToolTip::hideText();

    if (d->target && d->refusal.isEmpty()) {
        const Connection c = makeConnection(d->fixed, *d->target);
        if (d->original && c == *d->original) {
            setStatus({});
            return;
        }
        const std::optional<Connection> original = d->original;
        if (tryEdit(original ? tr("Reconnect") : tr("Connect"), [&](Document& doc) {
                if (original) doc.disconnect(*original);
                doc.connect(c);
            })) {
            setStatus(tr("Connected %1").arg(describe(c)));
        }
    } else if (d->target) {
        // Refused: the status line keeps the reason; nothing changes.
    } else if (d->original) {
        const Connection c = *d->original;
        if (tryEdit(tr("Disconnect"), [&](Document& doc) { doc.disconnect(c); })) {
            setStatus(tr("Disconnected %1").arg(describe(c)));
        }
    } else {
        setStatus({});
    }
}

}  // namespace glint::ui
