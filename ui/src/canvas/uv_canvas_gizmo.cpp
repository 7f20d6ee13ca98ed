// The UV canvas's operation gizmo (rotate, scale, split): its values, handles and
// drawing (glint/ui/canvas/uv_canvas.hpp).
#include "glint/ui/canvas/uv_canvas.hpp"

#include <algorithm>
#include <cmath>

#include <QPainter>
#include <QStringList>

#include "glint/error.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/math/angles.hpp"
#include "glint/ui/document/document_session.hpp"

#include "canvas/uv_canvas_internal.hpp"

namespace glint::ui {

using namespace canvas_detail;

// --- the operation gizmo (rotate, scale, split) ---------------------------------------

std::optional<UvCanvas::Gizmo> UvCanvas::gizmo() const {
    const QString current = session_->currentNode();
    if (current.isEmpty()) return std::nullopt;
    const Document& doc = session_->document();
    const Node* n = doc.findNode(current.toStdString());
    if (!n || (n->type != node_types::kRotate && n->type != node_types::kScale && n->type != node_types::kSplit))
        return std::nullopt;
    Gizmo g;
    g.node = n->id;
    g.type = n->type;
    const double frame = session_->currentFrame();
    const auto value = [&](const char* channel) {
        const auto it = session_->pendingValues().find({g.node, channel});
        return it != session_->pendingValues().end() ? it->second : doc.channelValue(g.node, channel, frame);
    };
    g.pivot = {value("pivot_u"), value("pivot_v")};
    g.angle = value("angle");
    if (g.type == node_types::kScale) g.scale = value("scale");
    if (g.type == node_types::kSplit) g.gap = value("gap");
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
    if (!g || g->type == node_types::kRotate) return std::nullopt;
    const QPointF c = toWidget(g->pivot);
    const QPointF dir = widgetDirection(g->angle);
    if (g->type == node_types::kScale) return c - 0.5 * kGizmoArm * std::clamp(g->scale, 0.0, 3.0) * dir;
    // Split: on the gap edge at +gap/2 along the normal, on the far side from the knob.
    const QPointF normal = QPointF(-dir.y(), dir.x()) * -1.0;
    return c - 1.2 * kGizmoArm * dir + 0.5 * g->gap * scale_ * normal;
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
    const auto handle = [&](const QPointF& at, double r, const QColor& col, double width) {
        p.setBrush(Qt::NoBrush);
        p.setPen(QPen(dark, width + 2.0));
        p.drawEllipse(at, r, r);
        p.setPen(QPen(col, width));
        p.drawEllipse(at, r, r);
        p.drawLine(at + QPointF(-r - 3.0, 0.0), at + QPointF(r + 3.0, 0.0));
        p.drawLine(at + QPointF(0.0, -r - 3.0), at + QPointF(0.0, r + 3.0));
    };
    // Where the pivot is for the current shift (the operation turns about it), faint.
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
    if (g.type == node_types::kRotate) {
        // The u direction for reference, and the arc of the turn.
        p.setPen(QPen(QColor(255, 214, 90, 90), 1.0, Qt::DashLine));
        p.drawLine(c, c + QPointF(kGizmoArm, 0.0));
        const double r = 0.45 * kGizmoArm;
        const double span = std::clamp(g.angle, -360.0, 360.0);
        p.setPen(QPen(QColor(255, 214, 90, 160), 1.0));
        p.drawArc(QRectF(c.x() - r, c.y() - r, 2 * r, 2 * r), 0, static_cast<int>(std::lround(span * 16.0)));
    } else if (g.type == node_types::kSplit) {
        // The cut line across the pivot and the two gap edges at +-gap/2 along its normal
        // (v units in the isotropic frame: gap/2 * scale_ pixels).
        const QPointF across = 2.5 * kGizmoArm * dir;
        const QPointF normal = QPointF(-dir.y(), dir.x()) * -1.0;   // (-sin, cos) on the widget: y down
        p.setPen(QPen(QColor(dark), 3.0));
        p.drawLine(c - across, c + across);
        p.setPen(QPen(QColor(255, 214, 90, 200), 1.0, Qt::DashLine));
        p.drawLine(c - across, c + across);
        if (g.gap > 0.0) {
            const QPointF off = 0.5 * g.gap * scale_ * normal;
            p.setPen(QPen(QColor(140, 230, 255, 200), 1.0));
            for (const double sgn : {1.0, -1.0}) p.drawLine(c - across + sgn * off, c + across + sgn * off);
        }
    } else {
        // The scale's axis across the pivot; ticks where its ends go at this scale.
        const QPointF across = 1.5 * kGizmoArm * dir;
        p.setPen(QPen(QColor(255, 214, 90, 110), 1.0, Qt::DashLine));
        p.drawLine(c - across, c + across);
        const QPointF normal(-dir.y(), dir.x());
        p.setPen(QPen(QColor(140, 230, 255, 220), 1.5));
        for (const double sgn : {1.0, -1.0}) {
            const QPointF at = c + sgn * 0.5 * kGizmoArm * std::clamp(g.scale, 0.0, 3.0) * dir;
            p.drawLine(at - 5.0 * normal, at + 5.0 * normal);
        }
    }
    // The amount handle (scale or gap), a small square.
    if (const auto at = gizmoAmountPos()) {
        p.setPen(QPen(dark, 1.2));
        p.setBrush(QColor(140, 230, 255));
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
    if (g.type == node_types::kScale) text += QStringLiteral("  ×%1").arg(g.scale, 0, 'f', 2);
    if (g.type == node_types::kSplit) text += tr("  gap %1").arg(g.gap, 0, 'f', 3);
    p.setPen(QColor(255, 236, 170));
    p.drawText(knob + QPointF(9.0, dir.y() > 0.0 ? 14.0 : -6.0), text);
}

}  // namespace glint::ui
