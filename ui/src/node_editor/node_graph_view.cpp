#include "node_editor/node_graph_view.hpp"

#include <algorithm>
#include <cmath>

#include <QContextMenuEvent>
#include <QKeyEvent>
#include <QMimeData>
#include <QMouseEvent>
#include <QPainter>
#include <QScrollBar>
#include <QWheelEvent>

#include "glint/ui/node_editor/node_editor.hpp"
#include "node_editor/node_items.hpp"

namespace glint::ui::node_editor {

namespace {
constexpr double kMinZoom = 0.2;
constexpr double kMaxZoom = 3.0;
const char* const kPaletteMime = "application/x-glint-node-type";

bool isEditorKey(const QKeyEvent* k) {
    const auto mods = k->modifiers() & ~Qt::KeypadModifier;
    switch (k->key()) {
        case Qt::Key_Delete:
        case Qt::Key_Backspace:
        case Qt::Key_F:
        case Qt::Key_A:
        case Qt::Key_Home:
        case Qt::Key_F2:
        case Qt::Key_Tab: return mods == Qt::NoModifier || (k->key() == Qt::Key_A && mods == Qt::ControlModifier);
        case Qt::Key_C:
        case Qt::Key_X:
        case Qt::Key_V:
        case Qt::Key_D: return mods == Qt::ControlModifier;
        default: return false;
    }
}
}  // namespace

NodeGraphView::NodeGraphView(NodeEditor& editor, QGraphicsScene* scene, QWidget* parent)
    : QGraphicsView(scene, parent), editor_(editor) {
    setRenderHint(QPainter::Antialiasing);
    setDragMode(QGraphicsView::RubberBandDrag);
    setTransformationAnchor(QGraphicsView::AnchorUnderMouse);
    setViewportUpdateMode(QGraphicsView::FullViewportUpdate);
    setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    setAcceptDrops(true);
    setFocusPolicy(Qt::StrongFocus);
    setMouseTracking(true);
}

double NodeGraphView::zoom() const { return transform().m11(); }

void NodeGraphView::setZoom(double z, const QPointF& anchorScenePos) {
    z = std::clamp(z, kMinZoom, kMaxZoom);
    const QPoint anchorView = mapFromScene(anchorScenePos);
    setTransform(QTransform::fromScale(z, z));
    // Keep the anchor under the same view point.
    const QPointF moved = mapToScene(anchorView) - anchorScenePos;
    centerOn(mapToScene(viewport()->rect().center()) - moved);
}

bool NodeGraphView::event(QEvent* event) {
    if (event->type() == QEvent::ShortcutOverride) {
        // Keep the editor's keys away from window-wide shortcuts while the canvas has focus.
        if (isEditorKey(static_cast<QKeyEvent*>(event))) {
            event->accept();
            return true;
        }
    }
    if (event->type() == QEvent::KeyPress) {
        auto* k = static_cast<QKeyEvent*>(event);
        if (k->key() == Qt::Key_Tab && (k->modifiers() & ~Qt::KeypadModifier) == Qt::NoModifier) {
            const QPoint cursor = viewport()->mapFromGlobal(QCursor::pos());
            editor_.openSearch(viewport()->rect().contains(cursor) ? cursor : viewport()->rect().center(), viewport()->rect().contains(cursor));
            return true;
        }
    }
    return QGraphicsView::event(event);
}

void NodeGraphView::drawBackground(QPainter* painter, const QRectF& rect) {
    painter->fillRect(rect, QColor(0x26, 0x27, 0x2a));
    const double z = zoom();
    auto drawGrid = [&](double step, const QColor& color) {
        if (step * z < 6.0) return;
        painter->setPen(QPen(color, 0.0));
        const double left = std::floor(rect.left() / step) * step;
        const double top = std::floor(rect.top() / step) * step;
        QVector<QLineF> lines;
        for (double x = left; x < rect.right(); x += step) lines.append(QLineF(x, rect.top(), x, rect.bottom()));
        for (double y = top; y < rect.bottom(); y += step) lines.append(QLineF(rect.left(), y, rect.right(), y));
        painter->drawLines(lines);
    };
    drawGrid(kGrid, QColor(0x2e, 0x30, 0x33));
    drawGrid(kGrid * 5.0, QColor(0x36, 0x38, 0x3c));
}

void NodeGraphView::resizeEvent(QResizeEvent* event) {
    QGraphicsView::resizeEvent(event);
    editor_.placeProblemLabel();
    if (autoFrame) {
        editor_.frameAll();
        autoFrame = true;
    }
}

void NodeGraphView::wheelEvent(QWheelEvent* event) {
    const double steps = event->angleDelta().y() / 120.0;
    if (steps == 0.0) return;
    autoFrame = false;
    setZoom(zoom() * std::pow(1.15, steps), mapToScene(event->position().toPoint()));
    event->accept();
}

void NodeGraphView::mousePressEvent(QMouseEvent* event) {
    setFocus(Qt::MouseFocusReason);
    autoFrame = false;
    const QPointF scenePos = mapToScene(event->position().toPoint());
    if (event->button() == Qt::MiddleButton ||
        (event->button() == Qt::LeftButton && (event->modifiers() & Qt::AltModifier))) {
        panning_ = true;
        autoFrame = false;
        panLast_ = event->position().toPoint();
        setCursor(Qt::ClosedHandCursor);
        event->accept();
        return;
    }
    if (event->button() == Qt::LeftButton && editor_.beginWireDrag(scenePos, event->modifiers())) {
        event->accept();
        return;
    }
    moving_ = event->button() == Qt::LeftButton;
    QGraphicsView::mousePressEvent(event);
}

void NodeGraphView::mouseMoveEvent(QMouseEvent* event) {
    if (panning_) {
        const QPoint d = event->position().toPoint() - panLast_;
        panLast_ = event->position().toPoint();
        horizontalScrollBar()->setValue(horizontalScrollBar()->value() - d.x());
        verticalScrollBar()->setValue(verticalScrollBar()->value() - d.y());
        event->accept();
        return;
    }
    if (editor_.wireDragging()) {
        editor_.moveWireDrag(mapToScene(event->position().toPoint()));
        event->accept();
        return;
    }
    QGraphicsView::mouseMoveEvent(event);
}

void NodeGraphView::mouseReleaseEvent(QMouseEvent* event) {
    if (panning_) {
        panning_ = false;
        unsetCursor();
        event->accept();
        return;
    }
    if (editor_.wireDragging()) {
        editor_.endWireDrag(mapToScene(event->position().toPoint()));
        event->accept();
        return;
    }
    QGraphicsView::mouseReleaseEvent(event);
    if (moving_ && event->button() == Qt::LeftButton) {
        moving_ = false;
        editor_.commitMoves();
    }
}

void NodeGraphView::mouseDoubleClickEvent(QMouseEvent* event) {
    const QPointF scenePos = mapToScene(event->position().toPoint());
    for (QGraphicsItem* item : scene()->items(scenePos)) {
        if (item->type() == NodeItem::Type) {
            auto* node = static_cast<NodeItem*>(item);
            editor_.selectNodes({node->id()});
            editor_.promptRename();
            event->accept();
            return;
        }
    }
    QGraphicsView::mouseDoubleClickEvent(event);
}

void NodeGraphView::keyPressEvent(QKeyEvent* event) {
    const auto mods = event->modifiers() & ~Qt::KeypadModifier;
    const QPoint cursor = viewport()->mapFromGlobal(QCursor::pos());
    if (mods == Qt::ControlModifier) {
        switch (event->key()) {
            case Qt::Key_C: editor_.copySelection(); return;
            case Qt::Key_X: editor_.cutSelection(); return;
            case Qt::Key_V: editor_.paste(); return;
            case Qt::Key_D: editor_.duplicateSelection(); return;
            case Qt::Key_A:
                for (QGraphicsItem* item : scene()->items()) item->setSelected(item->type() == NodeItem::Type);
                return;
            default: break;
        }
    }
    if (mods == Qt::NoModifier) {
        switch (event->key()) {
            case Qt::Key_Delete:
            case Qt::Key_Backspace: editor_.deleteSelection(); return;
            case Qt::Key_F: editor_.frameSelected(); return;
            case Qt::Key_A:
            case Qt::Key_Home: editor_.frameAll(); return;
            case Qt::Key_F2: editor_.promptRename(); return;
            case Qt::Key_Tab:
                editor_.openSearch(viewport()->rect().contains(cursor) ? cursor : viewport()->rect().center(), viewport()->rect().contains(cursor));
                return;
            default: break;
        }
    }
    QGraphicsView::keyPressEvent(event);
}

void NodeGraphView::contextMenuEvent(QContextMenuEvent* event) {
    editor_.showContextMenu(event->pos());
    event->accept();
}

void NodeGraphView::dragEnterEvent(QDragEnterEvent* event) {
    if (event->mimeData()->hasFormat(QString::fromLatin1(kPaletteMime))) event->acceptProposedAction();
}

void NodeGraphView::dragMoveEvent(QDragMoveEvent* event) {
    if (event->mimeData()->hasFormat(QString::fromLatin1(kPaletteMime))) event->acceptProposedAction();
}

void NodeGraphView::dropEvent(QDropEvent* event) {
    const QByteArray type = event->mimeData()->data(QString::fromLatin1(kPaletteMime));
    if (type.isEmpty()) return;
    editor_.addNode(QString::fromUtf8(type), mapToScene(event->position().toPoint()));
    event->acceptProposedAction();
}

}  // namespace glint::ui::node_editor
