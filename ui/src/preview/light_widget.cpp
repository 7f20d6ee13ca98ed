// The light-direction ball (glint/ui/preview/light_widget.hpp).
#include "glint/ui/preview/light_widget.hpp"

#include <algorithm>
#include <cmath>

#include <QComboBox>
#include <QMouseEvent>
#include <QPainter>
#include <QRadialGradient>

#include <glm/geometric.hpp>

#include "glint/error.hpp"
#include "glint/ui/document/document_session.hpp"

namespace glint::ui {

LightWidget::LightWidget(DocumentSession* session, QWidget* parent) : QWidget(parent), session_(session) {
    setObjectName(QStringLiteral("lightWidget"));
    setFixedSize(104, 128);
    setToolTip(tr("Light: drag the dot to where the light comes from (seen from the front). "
                  "Right drag or Shift: the back half."));
    kind_ = new QComboBox(this);
    kind_->setObjectName(QStringLiteral("lightKind"));
    kind_->addItem(tr("directional"));
    kind_->addItem(tr("point"));
    kind_->setGeometry(4, 104, 96, 22);
    connect(kind_, &QComboBox::activated, this, [this](int i) { setPointLight(i == 1); });
    connect(session_, &DocumentSession::documentChanged, this, [this] {
        kind_->setCurrentIndex(session_->document().scene.light.kind == Light::Kind::Point ? 1 : 0);
        update();
    });
}

QRectF LightWidget::ball() const { return compact_ ? QRectF(5, 2, 50, 50) : QRectF(8, 4, 88, 88); }

void LightWidget::setCompact(bool compact) {
    if (compact == compact_) return;
    compact_ = compact;
    setFixedSize(compact ? QSize(60, 76) : QSize(104, 128));
    kind_->setItemText(0, compact ? tr("dir.") : tr("directional"));
    kind_->setGeometry(compact ? QRect(2, 54, 56, 20) : QRect(4, 104, 96, 22));
    update();
}

glm::dvec3 LightWidget::towardsLight() const {
    const Light& l = session_->document().scene.light;
    glm::dvec3 t = l.kind == Light::Kind::Directional
                       ? -l.direction
                       : l.position - session_->evalContext().defaultOrigin.value_or(glm::dvec3(0.0));
    const double len = glm::length(t);
    return len > 0.0 ? t / len : glm::dvec3(0.0, 0.0, 1.0);
}

void LightWidget::setTowardsLight(const glm::dvec3& towards, std::uint64_t interaction) {
    const double len = glm::length(towards);
    if (!(len > 0.0)) return;
    const glm::dvec3 t = towards / len;
    try {
        session_->edit(
            tr("Move light"),
            [&](Document& d) {
                Light& l = d.scene.light;
                if (l.kind == Light::Kind::Directional) {
                    l.direction = -t;
                } else {
                    const glm::dvec3 o = session_->evalContext().defaultOrigin.value_or(glm::dvec3(0.0));
                    const double dist = std::max(0.1, glm::length(l.position - o));
                    l.position = o + dist * t;
                }
            },
            interaction);
    } catch (const InputError&) {
    }
}

void LightWidget::setPointLight(bool point) {
    const glm::dvec3 t = towardsLight();
    try {
        session_->edit(point ? tr("Point light") : tr("Directional light"), [&](Document& d) {
            Light& l = d.scene.light;
            const glm::dvec3 o = session_->evalContext().defaultOrigin.value_or(glm::dvec3(0.0));
            if (point && l.kind != Light::Kind::Point) l = Light::point(o + 5.0 * t);
            else if (!point && l.kind != Light::Kind::Directional) l = Light::directional(-t);
        });
    } catch (const InputError&) {
    }
}

void LightWidget::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    p.setBrush(QColor(20, 21, 25, 170));
    p.setPen(Qt::NoPen);
    p.drawRoundedRect(rect(), 4, 4);
    const QRectF b = ball();
    const glm::dvec3 t = towardsLight();
    const QPointF c = b.center();
    const double r = 0.5 * b.width();
    const QPointF dot(c.x() + t.x * r, c.y() - t.y * r);
    QRadialGradient g(t.z >= 0.0 ? dot : c, r * 1.6);
    g.setColorAt(0.0, QColor(235, 225, 205));
    g.setColorAt(1.0, QColor(60, 62, 72));
    p.setBrush(g);
    p.setPen(QPen(QColor(0, 0, 0, 120), 1.0));
    p.drawEllipse(b);
    p.setPen(QPen(QColor(255, 255, 255, 40), 1.0));
    p.setBrush(Qt::NoBrush);
    p.drawLine(QPointF(b.left(), c.y()), QPointF(b.right(), c.y()));
    p.drawLine(QPointF(c.x(), b.top()), QPointF(c.x(), b.bottom()));
    p.setPen(QPen(QColor(255, 200, 60), 2.0));
    p.setBrush(t.z >= 0.0 ? QBrush(QColor(255, 220, 90)) : QBrush(Qt::NoBrush));
    p.drawEllipse(dot, 5.0, 5.0);
    p.setPen(QColor(200, 200, 210));
    p.drawText(QRectF(b.left(), b.bottom() - 14, b.width(), 14), Qt::AlignCenter,
               t.z >= 0.0 ? tr("front") : tr("back"));
}

void LightWidget::dragTo(const QPointF& pos, bool back) {
    const QRectF b = ball();
    const double r = 0.5 * b.width();
    double x = (pos.x() - b.center().x()) / r;
    double y = -(pos.y() - b.center().y()) / r;
    const double len = std::hypot(x, y);
    if (len > 1.0) {
        x /= len;
        y /= len;
    }
    const double z = std::sqrt(std::max(0.0, 1.0 - x * x - y * y));
    setTowardsLight({x, y, back ? -z : z}, interaction_);
}

void LightWidget::mousePressEvent(QMouseEvent* event) {
    if (!ball().contains(event->position())) return;
    interaction_ = session_->newInteraction();
    back_ = event->button() == Qt::RightButton || (event->modifiers() & Qt::ShiftModifier);
    dragTo(event->position(), back_);
}

void LightWidget::mouseMoveEvent(QMouseEvent* event) {
    if (interaction_ != 0) dragTo(event->position(), back_);
}

void LightWidget::mouseReleaseEvent(QMouseEvent*) {
    if (interaction_ != 0) session_->endInteraction();
    interaction_ = 0;
}

}  // namespace glint::ui
