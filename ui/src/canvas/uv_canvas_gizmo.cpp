// The UV canvas's operation gizmo, drawn from the operation's description
// (glint/bake/operation.hpp): its values, handles and drawing (glint/ui/canvas/uv_canvas.hpp).
#include "glint/ui/canvas/uv_canvas.hpp"

#include <algorithm>
#include <cmath>

#include <QPainter>
#include <QPolygonF>
#include <QStringList>

#include "glint/error.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/math/angles.hpp"
#include "glint/ui/document/document_session.hpp"

#include "canvas/uv_canvas_internal.hpp"

namespace glint::ui {

using namespace canvas_detail;

// --- the operation gizmo, as the operation describes it (glint/bake/operation.hpp) ---

namespace {

// A point of the gizmo's frame (isotropic canvas units from the pivot, y up) on the widget,
// `scale` pixels a unit.
QPointF onWidget(const QPointF& pivot, glm::dvec2 at, double scale) { return pivot + QPointF(at.x * scale, -at.y * scale); }

}  // namespace

std::optional<UvCanvas::Gizmo> UvCanvas::gizmo() const {
    const QString current = session_->currentNode();
    if (current.isEmpty()) return std::nullopt;
    const Document& doc = session_->document();
    const Node* n = doc.findNode(current.toStdString());
    const OperationType* type = n ? findOperationType(n->type) : nullptr;
    if (!type || !type->gizmo.shown) return std::nullopt;
    Gizmo g;
    g.node = n->id;
    g.type = type;
    const double frame = session_->currentFrame();
    g.values.kind = type->kind;
    for (const OperationParam& param : type->params) {
        const auto it = session_->pendingValues().find({g.node, param.name});
        param.set(g.values, it != session_->pendingValues().end() ? it->second : doc.channelValue(g.node, param.name, frame));
    }
    g.pivot = g.values.pivot;
    g.angle = g.values.angle;
    return g;
}

std::optional<QPointF> UvCanvas::gizmoPivotPos() const {
    const auto g = gizmo();
    if (!g) return std::nullopt;
    return toWidget(g->pivot);
}

std::optional<QPointF> UvCanvas::gizmoAnglePos() const {
    const auto g = gizmo();
    if (!g) return std::nullopt;
    return toWidget(g->pivot) + kGizmoArm * widgetDirection(g->angle);
}

std::optional<QPointF> UvCanvas::gizmoAmountPos() const {
    const auto g = gizmo();
    if (!g || !g->type->gizmo.amountAt) return std::nullopt;
    return onWidget(toWidget(g->pivot), g->type->gizmo.amountAt(g->values, kGizmoArm / scale_), scale_);
}

std::optional<double> UvCanvas::gizmoAmountFor(const Gizmo& g, const QPointF& p) const {
    const OperationGizmo& desc = g.type->gizmo;
    if (!desc.amountFrom) return std::nullopt;
    const QPointF d = p - toWidget(g.pivot);
    double v = desc.amountFrom(g.values, glm::dvec2(d.x() / scale_, -d.y() / scale_), kGizmoArm / scale_);
    if (snap_ && desc.amountSnap > 0.0) v = std::round(v / desc.amountSnap) * desc.amountSnap;
    for (const OperationParam& param : g.type->params)
        if (param.name == desc.amountParam) v = std::clamp(v, param.min, param.max);
    return v;
}

void UvCanvas::setOperationChannels(const std::string& node, const std::vector<std::pair<std::string, double>>& values,
                                    const QString& text, std::uint64_t interaction) {
    const double frame = session_->currentFrame();
    DocumentSession::AtFrame done;
    try {
        done = session_->setChannelsAtFrame(text, node, values, interaction);
    } catch (const InputError& e) {
        emit statusMessage(QString::fromStdString(e.diagnostics().front().format()));
        return;
    }
    const auto& pending = done.pending;
    const bool keyed = !done.keyed.empty();
    QStringList parts;
    for (const auto& [channel, value] : values)
        parts << QStringLiteral("%1 %2").arg(QString::fromStdString(channel)).arg(value, 0, 'f', channel == "angle" ? 1 : 4);
    QString msg = tr("%1 %2: %3").arg(text, QString::fromStdString(node), parts.join(QStringLiteral("  ")));
    if (!pending.empty()) msg += tr("   (changed, not keyed: key it in the inspector; changing frame drops it)");
    else if (keyed) msg += tr("   (key at frame %1)").arg(frame);
    emit statusMessage(msg);
}

void UvCanvas::paintGizmo(QPainter& p, const Gizmo& g, const std::optional<glm::dvec2>& shift) const {
    const QPointF c = toWidget(g.pivot);
    const QColor accent(255, 214, 90);
    const QColor dark(20, 20, 24, 200);
    const QColor edge(140, 230, 255);
    const auto handle = [&](const QPointF& at, double r, const QColor& col, double width) {
        p.setBrush(Qt::NoBrush);
        p.setPen(QPen(dark, width + 2.0));
        p.drawEllipse(at, r, r);
        p.setPen(QPen(col, width));
        p.drawEllipse(at, r, r);
        p.drawLine(at + QPointF(-r - 3.0, 0.0), at + QPointF(r + 3.0, 0.0));
        p.drawLine(at + QPointF(0.0, -r - 3.0), at + QPointF(0.0, r + 3.0));
    };
    // Where the pivot is for the current shift (the operation works about it), faint.
    if (shift) {
        const glm::dvec2 at = g.pivot + glm::dvec2(shift->x - std::floor(shift->x), shift->y);
        const QPointF s = toWidget(at);
        if (pointDistance(s, c) > 1.0) {
            p.setPen(QPen(QColor(255, 214, 90, 70), 1.0, Qt::DotLine));
            p.drawLine(c, s);
        }
        handle(s, 4.0, QColor(255, 214, 90, 110), 1.0);
    }
    const QPointF dir = widgetDirection(g.angle);
    const QPointF knob = c + kGizmoArm * dir;
    p.setBrush(Qt::NoBrush);
    // The operation's own lines.
    if (g.type->gizmo.strokes) {
        for (const GizmoStroke& stroke : g.type->gizmo.strokes(g.values, kGizmoArm / scale_)) {
            QPolygonF line;
            for (const glm::dvec2& at : stroke.points) line << onWidget(c, at, scale_);
            switch (stroke.style) {
                case GizmoStyle::Reference: p.setPen(QPen(QColor(255, 214, 90, 90), 1.0, Qt::DashLine)); break;
                case GizmoStyle::Axis: p.setPen(QPen(QColor(255, 214, 90, 110), 1.0, Qt::DashLine)); break;
                case GizmoStyle::Cut:
                    p.setPen(QPen(dark, 3.0));
                    p.drawPolyline(line);
                    p.setPen(QPen(QColor(255, 214, 90, 200), 1.0, Qt::DashLine));
                    break;
                case GizmoStyle::Edge: p.setPen(QPen(QColor(140, 230, 255, 220), 1.5)); break;
                case GizmoStyle::Sweep: p.setPen(QPen(QColor(255, 214, 90, 160), 1.0)); break;
            }
            p.drawPolyline(line);
        }
    }
    // The amount handle, a small square.
    if (const auto at = gizmoAmountPos()) {
        p.setPen(QPen(dark, 1.2));
        p.setBrush(edge);
        p.drawRect(QRectF(at->x() - 4.0, at->y() - 4.0, 8.0, 8.0));
        p.setBrush(Qt::NoBrush);
    }
    // The arm and its knob.
    p.setPen(QPen(dark, 3.0));
    p.drawLine(c, knob);
    p.setPen(QPen(accent, 1.5));
    p.drawLine(c, knob);
    p.setPen(QPen(dark, 1.2));
    p.setBrush(accent);
    p.drawEllipse(knob, 5.0, 5.0);
    handle(c, 6.0, accent, 1.5);
    // Read-out by the knob.
    QString text = QStringLiteral("%1°").arg(g.angle, 0, 'f', 1);
    if (g.type->gizmo.readout) text += QString::fromStdString(g.type->gizmo.readout(g.values));
    p.setPen(QColor(255, 236, 170));
    p.drawText(knob + QPointF(9.0, dir.y() > 0.0 ? 14.0 : -6.0), text);
}

}  // namespace glint::ui
