// The UV canvas's view transform: canvas <-> widget coordinates, framing, zoom and pan
// (glint/ui/canvas/uv_canvas.hpp).
#include "glint/ui/canvas/uv_canvas.hpp"

#include <algorithm>
#include <cmath>

#include <QWheelEvent>

#include "canvas/uv_canvas_internal.hpp"

namespace glint::ui {

using namespace canvas_detail;

QPointF UvCanvas::toWidget(const glm::dvec2& uv) const {
    return {origin_.x() + uv.x * 2.0 * scale_, origin_.y() - uv.y * scale_};
}

glm::dvec2 UvCanvas::toUv(const QPointF& p) const {
    return {(p.x() - origin_.x()) / (2.0 * scale_), (origin_.y() - p.y()) / scale_};
}

void UvCanvas::frameAll() {
    const double margin = 0.06;
    const double w = std::max(1, width());
    const double h = std::max(1, height());
    scale_ = std::min(w / (2.0 * (1.0 + 2.0 * margin)), h / (1.0 + 2.0 * margin));
    origin_ = QPointF(0.5 * w - scale_, 0.5 * h + 0.5 * scale_);
    framed_ = true;
    update();
}

void UvCanvas::zoomBy(double factor, const QPointF& about) {
    const glm::dvec2 uv = toUv(about);
    scale_ = std::clamp(scale_ * factor, 20.0, 40000.0);
    const QPointF moved = toWidget(uv);
    origin_ += about - moved;
    update();
}

void UvCanvas::resizeEvent(QResizeEvent* event) {
    QWidget::resizeEvent(event);
    frameAll();
}

QRectF UvCanvas::uvRect(double u0, double v0, double u1, double v1) const {
    return QRectF(toWidget({u0, v1}), toWidget({u1, v0}));
}

glm::dvec2 UvCanvas::snapped(const glm::dvec2& uv) const {
    if (!snap_) return uv;
    return {std::round(uv.x / kGridU) * kGridU, std::round(uv.y / kGridV) * kGridV};
}

void UvCanvas::wheelEvent(QWheelEvent* event) {
    const double steps = event->angleDelta().y() / 120.0;
    if (steps != 0.0) zoomBy(std::pow(1.15, steps), event->position());
    event->accept();
}

}  // namespace glint::ui
