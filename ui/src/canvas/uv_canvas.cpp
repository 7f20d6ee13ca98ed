// The UV canvas (glint/ui/canvas/uv_canvas.hpp): construction, tools, the layers shown, and
// the mouse and keys. The rest is split by what it does: uv_canvas_view.cpp (view
// transform), uv_canvas_shape.cpp (shape editing), uv_canvas_gizmo.cpp (operation gizmos),
// uv_canvas_backdrop.cpp and uv_canvas_paint.cpp (drawing), uv_canvas_panel.cpp (tool bars).
#include "glint/ui/canvas/uv_canvas.hpp"

#include <algorithm>
#include <cmath>

#include <QKeyEvent>
#include <QMouseEvent>

#include "glint/graph/edit_ops.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/math/angles.hpp"
#include "glint/math/texture_space.hpp"
#include "glint/ui/document/document_helpers.hpp"
#include "glint/ui/document/document_session.hpp"
#include "glint/ui/style.hpp"

#include "canvas/uv_canvas_internal.hpp"

namespace glint::ui {

using namespace canvas_detail;

UvCanvas::UvCanvas(DocumentSession* session, QWidget* parent) : QWidget(parent), session_(session) {
    setObjectName(QStringLiteral("uvCanvas"));
    setFocusPolicy(Qt::StrongFocus);
    setMouseTracking(true);
    setMinimumSize(320, 180);
    setAttribute(Qt::WA_OpaquePaintEvent);
    // Undo / redo: a half-drawn outline or a modal move belongs to the state left; back to Select.
    connect(session_, &DocumentSession::historyMoved, this, [this] {
        if (modal_ != Modal::None) {
            modal_ = Modal::None;
            drag_ = Drag::None;
            interaction_ = 0;
        }
        drawing_.clear();
        if (tool_ == Tool::Draw) setTool(Tool::Select);
    });
    connect(session_, &DocumentSession::documentEdited, this, [this](const DocumentChange& change) {
        if (change.onlyMoved()) return;   // a node moved in the node editor: no shape changed
        pruneSelection();
        update();
    });
    connect(session_, &DocumentSession::currentNodeChanged, this, [this] {
        selection_.clear();
        emit selectionChanged();
        update();
    });
    connect(session_, &DocumentSession::currentFrameChanged, this, [this] { update(); });
    connect(session_, &DocumentSession::viewEyeChanged, this, [this] { update(); });
    connect(session_, &DocumentSession::pendingChanged, this, [this] { update(); });
    connect(session_, &DocumentSession::poseDragChanged, this, [this] { update(); });   // the dashed outline follows
    connect(session_, &DocumentSession::meshChanged, this, [this] { update(); });
}

UvCanvas::~UvCanvas() = default;

void UvCanvas::setTool(Tool tool) {
    if (tool == tool_) return;
    if (tool_ == Tool::Draw) drawing_.clear();
    tool_ = tool;
    setCursor(tool == Tool::Draw ? Qt::CrossCursor : Qt::ArrowCursor);
    emit toolChanged(tool);
    emit statusMessage(tool == Tool::Draw ? tr("Draw: click to add points; click the first point or press Enter to close, Esc to cancel")
                                          : tr("Select: click or box-drag points; G move, R rotate, S scale, C corner/smooth"));
    update();
}

void UvCanvas::setSnapToGrid(bool on) {
    snap_ = on;
    update();
}

QString UvCanvas::layerId() const {
    return QString::fromStdString(editedLayer(session_->document(), session_->currentNode().toStdString()));
}

Shape UvCanvas::layerShape() const {
    const QString id = layerId();
    if (id.isEmpty()) return {};
    return session_->displayedShape(id.toStdString()).value_or(Shape{});
}

std::vector<UvCanvas::LayerView> UvCanvas::layers() const {
    std::vector<LayerView> out;
    const Document& doc = session_->document();
    std::shared_ptr<const Evaluated> ev;
    try {
        ev = session_->displayed();
    } catch (const std::exception&) {
    }
    const auto ids = highlightLayers(doc);
    for (std::size_t i = 0; i < ids.size(); ++i) {
        LayerView lv;
        lv.id = QString::fromStdString(ids[i]);
        lv.colour = layerColour(static_cast<int>(i));
        lv.drawn = session_->displayedShape(ids[i]).value_or(Shape{});
        if (ev) {
            for (const LayerSpec& l : ev->sphere.layers)
                if (l.name == ids[i]) {
                    lv.spec = l;
                    lv.offset = computeOffset(l.motion, ev->scene.eye, ev->scene.light, ev->sphere.origin);
                }
        }
        out.push_back(std::move(lv));
    }
    return out;
}

// --- mouse and keys ---------------------------------------------------------------------

void UvCanvas::mousePressEvent(QMouseEvent* event) {
    const QPointF p = event->position();
    mouse_ = p;
    setFocus(Qt::MouseFocusReason);
    if (drag_ == Drag::Modal) {
        endModal(event->button() == Qt::LeftButton);
        return;
    }
    if (event->button() == Qt::MiddleButton ||
        (event->button() == Qt::LeftButton && (event->modifiers() & Qt::AltModifier))) {
        drag_ = Drag::Pan;
        pressPos_ = p;
        setCursor(Qt::ClosedHandCursor);
        return;
    }
    if (event->button() == Qt::RightButton) {
        if (tool_ == Tool::Draw && !drawing_.empty()) cancelPendingOutline();
        return;
    }
    if (event->button() != Qt::LeftButton) return;

    if (tool_ == Tool::Draw) {
        if (drawing_.size() >= limits::kMinPointsPerOutline && pointDistance(p, toWidget(drawing_.front())) <= kPickRadius) {
            closePendingOutline();
            return;
        }
        drawing_.push_back(keepOnCanvas(snapped(toUv(p))));
        update();
        return;
    }

    // The operation gizmo's handles, before the points when the press is right on one.
    if (const auto g = gizmo()) {
        const QPointF c = toWidget(g->pivot);
        const double dc = pointDistance(p, c);
        const double dk = pointDistance(p, c + kGizmoArm * widgetDirection(g->angle));
        if (std::min(dc, dk) <= kHandleRadius) {
            drag_ = dk < dc ? Drag::GizmoAngle : Drag::GizmoPivot;
            gizmoStart_ = g;
            pressPos_ = p;
            interaction_ = session_->newInteraction();
            emit statusMessage(drag_ == Drag::GizmoAngle ? tr("Drag to turn the angle of %1").arg(QString::fromStdString(g->node))
                                                         : tr("Drag to move the pivot of %1").arg(QString::fromStdString(g->node)));
            return;
        }
        if (const auto at = gizmoAmountPos(); at && pointDistance(p, *at) <= kHandleRadius) {
            drag_ = Drag::GizmoAmount;
            gizmoStart_ = g;
            pressPos_ = p;
            interaction_ = session_->newInteraction();
            emit statusMessage(QString::fromStdString(g->type->gizmo.amountHint).arg(QString::fromStdString(g->node)));
            return;
        }
    }

    const Shape shape = layerShape();
    const bool shift = (event->modifiers() & (Qt::ShiftModifier | Qt::ControlModifier)) != 0;
    if (auto hit = pointAt(p, shape)) {
        if (shift) {
            auto sel = selection_;
            if (!sel.erase(*hit)) sel.insert(*hit);
            setSelection(std::move(sel));
            if (!selection_.contains(*hit)) return;
        } else if (!selection_.contains(*hit)) {
            setSelection({*hit});
        }
        drag_ = Drag::Points;
        dragAnchor_ = *hit;
        dragStartShape_ = shape;
        pressPos_ = p;
        interaction_ = session_->newInteraction();
        return;
    }
    if (auto other = otherLayerPointAt(p)) {
        session_->setCurrentNode(other->first);
        setSelection({other->second});
        drag_ = Drag::Points;
        dragAnchor_ = other->second;
        dragStartShape_ = layerShape();
        pressPos_ = p;
        interaction_ = session_->newInteraction();
        return;
    }
    drag_ = Drag::Box;
    pressPos_ = p;
    boxStartSelection_ = shift ? selection_ : std::set<PointRef>{};
    if (!shift) setSelection({});
}

void UvCanvas::mouseMoveEvent(QMouseEvent* event) {
    const QPointF p = event->position();
    const QPointF last = mouse_;
    mouse_ = p;
    switch (drag_) {
        case Drag::Pan:
            origin_ += p - last;
            update();
            return;
        case Drag::Modal:
            updateModal(p);
            return;
        case Drag::Points: {
            if (!dragAnchor_) return;
            const auto& anchor = dragStartShape_.outlines[static_cast<std::size_t>(dragAnchor_->first)]
                                     .points[static_cast<std::size_t>(dragAnchor_->second)];
            const glm::dvec2 target = snapped(anchor.uv + (toUv(p) - toUv(pressPos_)));
            const auto sel = selection_;
            const Shape start = dragStartShape_;
            const glm::dvec2 delta{target.x - anchor.uv.x, clampDeltaV(start, sel, target.y - anchor.uv.y)};
            editShape(
                tr("Move points"),
                [&](Shape& s) {
                    s = start;
                    for (const auto& [o, i] : sel)
                        s.outlines[static_cast<std::size_t>(o)].points[static_cast<std::size_t>(i)].uv += delta;
                },
                interaction_);
            // v stops at the poles; u goes on past the seam, where the shape wraps: said, and
            // the point is drawn where it lands on the sphere too (paintEvent).
            const glm::dvec2 moved = anchor.uv + delta;
            if (moved.x < 0.0 || moved.x >= 1.0)
                emit statusMessage(tr("u %1 is past the seam: the shape wraps around the sphere, this point is at u %2 "
                                      "there (drawn hollow); v stops at 0 and 1")
                                       .arg(moved.x, 0, 'f', 3)
                                       .arg(wrapU(moved.x), 0, 'f', 3));
            return;
        }
        case Drag::GizmoPivot: {
            if (!gizmoStart_) return;
            const glm::dvec2 to = keepOnCanvas(snapped(gizmoStart_->pivot + (toUv(p) - toUv(pressPos_))));
            setOperationChannels(gizmoStart_->node, {{"pivot_u", to.x}, {"pivot_v", to.y}}, tr("Move pivot"), interaction_);
            update();
            return;
        }
        case Drag::GizmoAngle: {
            if (!gizmoStart_) return;
            // Turned by as much as the mouse turned about the pivot since the press; taken
            // the whole turn nearest the value shown, so that it runs on past +-180.
            const QPointF c = toWidget(gizmoStart_->pivot);
            double a = gizmoStart_->angle + widgetAngle(p - c) - widgetAngle(pressPos_ - c);
            const auto now = gizmo();
            const double ref = now ? now->angle : gizmoStart_->angle;
            a -= 360.0 * std::round((a - ref) / 360.0);
            if (snap_) a = std::round(a / 15.0) * 15.0;
            a = std::clamp(a, -3600.0, 3600.0);
            setOperationChannels(gizmoStart_->node, {{"angle", a}}, tr("Set angle"), interaction_);
            update();
            return;
        }
        case Drag::GizmoAmount: {
            if (!gizmoStart_) return;
            // The handle follows the mouse as the operation reads it (along a scale's axis,
            // across a split's cut).
            if (const auto v = gizmoAmountFor(*gizmoStart_, p)) {
                const std::string& channel = gizmoStart_->type->gizmo.amountParam;
                setOperationChannels(gizmoStart_->node, {{channel, *v}}, tr("Set %1").arg(QString::fromStdString(channel)),
                                     interaction_);
            }
            update();
            return;
        }
        case Drag::Box: {
            const QRectF box = QRectF(pressPos_, p).normalized();
            auto sel = boxStartSelection_;
            const Shape s = layerShape();
            for (std::size_t o = 0; o < s.outlines.size(); ++o)
                for (std::size_t i = 0; i < s.outlines[o].points.size(); ++i)
                    if (box.contains(toWidget(s.outlines[o].points[i].uv)))
                        sel.insert({static_cast<int>(o), static_cast<int>(i)});
            if (sel != selection_) {
                selection_ = std::move(sel);
                emit selectionChanged();
            }
            update();
            return;
        }
        case Drag::None:
            break;
    }
    if (tool_ == Tool::Draw) update();
    const glm::dvec2 uv = toUv(p);
    emit statusMessage(QStringLiteral("u %1  v %2").arg(uv.x, 0, 'f', 4).arg(uv.y, 0, 'f', 4));
}

void UvCanvas::mouseReleaseEvent(QMouseEvent* event) {
    if (drag_ == Drag::Modal) return;
    if (drag_ == Drag::Pan) setCursor(tool_ == Tool::Draw ? Qt::CrossCursor : Qt::ArrowCursor);
    drag_ = Drag::None;
    dragAnchor_.reset();
    gizmoStart_.reset();
    if (interaction_ != 0) session_->endInteraction();   // the preview refines now
    interaction_ = 0;
    update();
    QWidget::mouseReleaseEvent(event);
}

void UvCanvas::mouseDoubleClickEvent(QMouseEvent* event) {
    const QPointF p = event->position();
    if (event->button() != Qt::LeftButton) return;
    if (tool_ == Tool::Draw) {
        // The first click of the double click added the point; the second closes.
        if (drawing_.size() >= limits::kMinPointsPerOutline) closePendingOutline();
        return;
    }
    const Shape shape = layerShape();
    if (pointAt(p, shape)) return;
    if (auto edge = edgeAt(p, shape)) insertPoint(edge->first, edge->second, snapped(toUv(p)));
}

void UvCanvas::keyPressEvent(QKeyEvent* event) {
    const int key = event->key();
    if (drag_ == Drag::Modal) {
        if (key == Qt::Key_Escape) endModal(false);
        else if (key == Qt::Key_Return || key == Qt::Key_Enter) endModal(true);
        return;
    }
    if (tool_ == Tool::Draw) {
        if (key == Qt::Key_Return || key == Qt::Key_Enter) {
            closePendingOutline();
            return;
        }
        if (key == Qt::Key_Escape) {
            if (drawing_.empty()) setTool(Tool::Select);
            else cancelPendingOutline();
            return;
        }
        if (key == Qt::Key_Backspace && !drawing_.empty()) {
            drawing_.pop_back();
            update();
            return;
        }
    }
    const bool plain = (event->modifiers() & (Qt::ControlModifier | Qt::AltModifier | Qt::MetaModifier)) == 0;
    if (plain) {
        switch (key) {
            case Qt::Key_Delete:
            case Qt::Key_Backspace: deleteSelection(); return;
            case Qt::Key_Escape: clearSelection(); return;
            case Qt::Key_G: startModal(Modal::Grab); return;
            case Qt::Key_R: startModal(Modal::Rotate); return;
            case Qt::Key_S: startModal(Modal::Scale); return;
            case Qt::Key_C: toggleSmooth(); return;
            case Qt::Key_K: keySelectedPoints(); return;
            case Qt::Key_A: selectAll(); return;
            case Qt::Key_P: setTool(Tool::Draw); return;
            case Qt::Key_V: setTool(Tool::Select); return;
            case Qt::Key_Home: frameAll(); return;
            default: break;
        }
    }
    QWidget::keyPressEvent(event);
}

}  // namespace glint::ui
