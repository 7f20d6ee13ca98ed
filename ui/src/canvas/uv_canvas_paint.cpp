// The UV canvas's paint: masks, shifted and drawn outlines, points, the gizmo and the
// read-out over the backdrop (glint/ui/canvas/uv_canvas.hpp).
#include "glint/ui/canvas/uv_canvas.hpp"

#include <algorithm>
#include <cmath>

#include <QPainter>
#include <QPainterPath>

#include "glint/bake/layer_ops.hpp"
#include "glint/math/texture_space.hpp"
#include "glint/shape/mask.hpp"
#include "glint/ui/document/document_session.hpp"
#include "glint/ui/style.hpp"

#include "canvas/uv_canvas_internal.hpp"

namespace glint::ui {

using namespace canvas_detail;

void UvCanvas::paintEvent(QPaintEvent*) {
    if (!framed_) frameAll();
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    // The texture space's backdrop and, over the masks, its grid and labels: drawn once
    // per view (size, zoom, pan, snap), not per frame (a drag step repaints the canvas).
    updateBackdrop();
    p.drawImage(QPointF(0.0, 0.0), backdrop_.under);

    const std::vector<LayerView> views = layers();
    const QString edited = layerId();

    // Masks underneath, in the layers' colours (wrapped copies included).
    for (const LayerView& lv : views) {
        const Shape& shape = lv.spec ? lv.spec->shape : lv.drawn;
        const double softness = lv.spec ? lv.spec->softness : 0.0;
        const MaskCache& mask = maskImage(lv.id, shape, softness, lv.colour);
        if (mask.rows == 0) continue;
        const double v0 = static_cast<double>(mask.rowBegin) / DocumentSession::kCanvasMaskHeight;
        const double v1 = v0 + static_cast<double>(mask.rows) / DocumentSession::kCanvasMaskHeight;
        for (int k = -1; k <= 1; ++k) p.drawImage(uvRect(k, v0, k + 1.0, v1), mask.image);
    }

    p.drawImage(QPointF(0.0, 0.0), backdrop_.over);

    const double tol = std::max(1e-5, 0.35 / (2.0 * scale_));
    // Each outline flattened once, its wrapped copies offset from it; a copy that is off
    // the widget is not stroked (stroking antialiased and dashed paths is most of this
    // paint's cost on a CPU raster, and it runs on every drag step).
    const QRectF visible = QRectF(rect()).adjusted(-4.0, -4.0, 4.0, 4.0);
    const auto flattened = [&](const Outline& o) {
        Shape one;
        one.outlines.push_back(o);
        return flattenShape(one, tol);
    };
    const auto strokeCopies = [&](const std::vector<Polygon>& polys, double du0, const auto& penFor) {
        for (int k = -1; k <= 1; ++k) {
            QPainterPath path;
            for (const Polygon& poly : polys) {
                if (poly.empty()) continue;
                path.moveTo(toWidget(poly.front() + glm::dvec2(du0 + k, 0.0)));
                for (std::size_t i = 1; i < poly.size(); ++i) path.lineTo(toWidget(poly[i] + glm::dvec2(du0 + k, 0.0)));
                path.closeSubpath();
            }
            if (!path.controlPointRect().intersects(visible)) continue;
            p.setPen(penFor(k));
            p.drawPath(path);
        }
    };
    p.setBrush(Qt::NoBrush);

    // The shifted outlines: where each highlight is for the current camera and light.
    for (const LayerView& lv : views) {
        if (!lv.spec || !lv.offset) continue;
        const Shape shifted = displaceShape(lv.spec->shape, {lv.offset->du, lv.offset->dv});
        // After the layer's operations (docs/operations.md): each point of the outline
        // taken through their forward maps, long edges cut first so that they bend.
        const std::vector<ResolvedOp> ops = resolveOps(*lv.spec, *lv.offset);
        const auto moved = [&](std::vector<Polygon> polys) {
            if (ops.empty()) return polys;
            for (Polygon& poly : polys) {
                Polygon dense;
                for (std::size_t i = 0; i < poly.size(); ++i) {
                    const glm::dvec2 a = poly[i], b = poly[(i + 1) % poly.size()];
                    const int steps = std::clamp(static_cast<int>(glm::length(b - a) / 0.004), 1, 256);
                    for (int k = 0; k < steps; ++k) dense.push_back(forwardPoint(ops, a + (b - a) * (k / double(steps))));
                }
                poly = std::move(dense);
            }
            return polys;
        };
        QColor c = lv.colour.lighter(140);
        c.setAlpha(lv.id == edited ? 230 : 140);
        // Pens at most one pixel wide take the raster engine's fast (cosmetic) stroker, about
        // ten times cheaper than a wider antialiased or dashed stroke.
        const QPen pen(c, 1.0, Qt::DashLine);
        for (const Outline& o : shifted.outlines)   // the copy nearest [0, 1) in the middle
            strokeCopies(moved(flattened(o)), -std::floor(lv.offset->du), [&](int) { return pen; });
    }

    // Drawn outlines: the other layers thin, the edited one with its points.
    for (const LayerView& lv : views) {
        const bool isEdited = lv.id == edited;
        const auto penFor = [&](int k) {
            QColor c = lv.colour;
            c.setAlpha(k == 0 ? (isEdited ? 255 : 150) : (isEdited ? 90 : 50));
            return QPen(c, isEdited && k == 0 ? 2.0 : 1.0);
        };
        for (const Outline& o : lv.drawn.outlines) strokeCopies(flattened(o), 0.0, penFor);
    }
    bool wrapsPastSeam = false;
    if (!edited.isEmpty()) {
        const Shape shape = layerShape();
        QColor col = views.empty() ? QColor(255, 160, 60) : QColor(255, 160, 60);
        for (const LayerView& lv : views)
            if (lv.id == edited) col = lv.colour;
        for (std::size_t o = 0; o < shape.outlines.size(); ++o)
            for (std::size_t i = 0; i < shape.outlines[o].points.size(); ++i) {
                const ControlPoint& cp = shape.outlines[o].points[i];
                const QPointF at = toWidget(cp.uv);
                const bool sel = selection_.contains({static_cast<int>(o), static_cast<int>(i)});
                // An animated point has a ring in the inspector's key colours: green animated,
                // yellow keyed at this frame, orange changed and not keyed.
                const QString state = pointKeyState({static_cast<int>(o), static_cast<int>(i)});
                if (state == QLatin1String("animated") || state == QLatin1String("keyed") ||
                    state == QLatin1String("changed")) {
                    const QColor ring = state == QLatin1String("changed") ? QColor(0xff, 0x8c, 0x3a)
                                        : state == QLatin1String("keyed") ? QColor(0xf2, 0xd1, 0x4b)
                                                                          : QColor(0x6f, 0xd0, 0x8c);
                    p.setBrush(Qt::NoBrush);
                    p.setPen(QPen(ring, 2.0));
                    p.drawEllipse(at, kPointRadius + 4.0, kPointRadius + 4.0);
                }
                p.setPen(QPen(sel ? QColor(255, 255, 255) : col.darker(160), 1.2));
                p.setBrush(sel ? QColor(255, 236, 140) : col);
                const double r = sel ? kPointRadius + 1.0 : kPointRadius;
                if (cp.smooth) p.drawEllipse(at, r, r);
                else p.drawRect(QRectF(at.x() - r, at.y() - r, 2 * r, 2 * r));
                // Past the seam the point is drawn hollow where it lands on the sphere too.
                if (cp.uv.x < 0.0 || cp.uv.x >= 1.0) {
                    const QPointF wrapped = toWidget({wrapU(cp.uv.x), cp.uv.y});
                    p.save();
                    p.setBrush(Qt::NoBrush);
                    p.setPen(QPen(sel ? QColor(255, 236, 140) : col, 1.2, Qt::DashLine));
                    p.drawEllipse(wrapped, r + 1.0, r + 1.0);
                    p.restore();
                    wrapsPastSeam = true;
                }
                if (cp.weight != 1.0) {
                    p.setPen(QColor(230, 230, 240));
                    p.drawText(at + QPointF(r + 3, -r - 2), QStringLiteral("w %1").arg(cp.weight, 0, 'g', 3));
                }
            }
    }

    // The current operation's gizmo, over the outlines.
    if (const auto g = gizmo()) {
        std::optional<glm::dvec2> shift;
        for (const LayerView& lv : views)
            if (lv.id == edited && lv.offset) shift = glm::dvec2(lv.offset->du, lv.offset->dv);
        paintGizmo(p, *g, shift);
    }

    // The outline being drawn.
    if (tool_ == Tool::Draw && !drawing_.empty()) {
        p.setPen(QPen(QColor(255, 236, 140), 1.5));
        p.setBrush(Qt::NoBrush);
        for (std::size_t i = 1; i < drawing_.size(); ++i) p.drawLine(toWidget(drawing_[i - 1]), toWidget(drawing_[i]));
        p.setPen(QPen(QColor(255, 236, 140, 150), 1.0, Qt::DashLine));
        p.drawLine(toWidget(drawing_.back()), toWidget(snapped(toUv(mouse_))));
        for (std::size_t i = 0; i < drawing_.size(); ++i) {
            const QPointF at = toWidget(drawing_[i]);
            const bool closing = i == 0 && drawing_.size() >= 3 && pointDistance(mouse_, at) <= kPickRadius;
            p.setPen(QPen(Qt::white, 1.0));
            p.setBrush(closing ? QColor(120, 255, 160) : QColor(255, 236, 140));
            p.drawRect(QRectF(at.x() - kPointRadius, at.y() - kPointRadius, 2 * kPointRadius, 2 * kPointRadius));
        }
    }

    if (drag_ == Drag::Box) {
        p.setPen(QPen(QColor(140, 190, 255), 1.0, Qt::DashLine));
        p.setBrush(QColor(140, 190, 255, 40));
        p.drawRect(QRectF(pressPos_, mouse_).normalized());
    }

    // Read-out: the edited layer and where it is now.
    QString hud = edited.isEmpty() ? tr("No highlight layer: press P and click to draw one")
                                   : tr("Layer %1").arg(edited);
    for (const LayerView& lv : views)
        if (lv.id == edited && lv.offset)
            hud += QStringLiteral("   du %1  dv %2").arg(lv.offset->du, 0, 'f', 3).arg(lv.offset->dv, 0, 'f', 3);
    if (wrapsPastSeam) hud += tr("   (points past the seam wrap: drawn hollow where they land)");
    hud += tool_ == Tool::Draw ? tr("   [draw]") : QString();
    if (modal_ != Modal::None)
        hud += modal_ == Modal::Grab ? tr("   [move]") : modal_ == Modal::Rotate ? tr("   [rotate]") : tr("   [scale]");
    hud_ = hud;
    p.setPen(QColor(220, 222, 230));
    p.drawText(QRectF(8, height() - 22, width() - 16, 18), Qt::AlignLeft | Qt::AlignVCenter, hud);
}

}  // namespace glint::ui
