#include "node_editor/node_items.hpp"

#include <algorithm>
#include <cmath>

#include <QFontMetricsF>
#include <QPainter>
#include <QPainterPathStroker>
#include <QStyleOptionGraphicsItem>

namespace glint::ui::node_editor {

QColor portColor(PortType type) {
    switch (type) {
        case PortType::Layer: return QColor(0xf0, 0xb4, 0x3c);
        case PortType::Cubemap: return QColor(0x4c, 0xa8, 0xf0);
        case PortType::Shading: return QColor(0x78, 0xd2, 0x78);
    }
    return QColor(0xc0, 0xc0, 0xc0);
}

QColor categoryColor(const QString& category) {
    if (category == QLatin1String("Highlight")) return QColor(0x8a, 0x5a, 0x1e);
    if (category == QLatin1String("Sphere")) return QColor(0x22, 0x5a, 0x8a);
    if (category == QLatin1String("Shading")) return QColor(0x2e, 0x6e, 0x3a);
    const auto h = static_cast<int>(qHash(category) % 360u);
    return QColor::fromHsv(h, 120, 120);
}

NodeItem::NodeItem(const Node& node, const NodeType* type) {
    setFlags(ItemIsSelectable | ItemIsMovable | ItemSendsGeometryChanges);
    setAcceptHoverEvents(true);
    setZValue(1.0);
    setNode(node, type);
}

void NodeItem::setNode(const Node& node, const NodeType* type) {
    prepareGeometryChange();
    id_ = QString::fromStdString(node.id);
    typeName_ = QString::fromStdString(node.type);
    inputs_.clear();
    outputs_.clear();
    if (type) {
        displayName_ = QString::fromStdString(type->displayName.empty() ? type->name : type->displayName);
        category_ = QString::fromStdString(type->category);
        description_ = QString::fromStdString(type->description);
        for (const auto& p : type->inputs)
            inputs_.push_back({QString::fromStdString(p.name), p.type, p.multi, QString::fromStdString(p.description)});
        for (const auto& p : type->outputs)
            outputs_.push_back({QString::fromStdString(p.name), p.type, p.multi, QString::fromStdString(p.description)});
    } else {
        displayName_ = typeName_ + QStringLiteral(" (unknown type)");
    }
    setToolTip(problem_.isEmpty() ? QStringLiteral("%1 (%2)\n%3").arg(id_, displayName_, description_)
                                  : QStringLiteral("%1: %2").arg(id_, problem_));
    update();
}

double NodeItem::height() const {
    const auto rows = std::max<std::size_t>({inputs_.size(), outputs_.size(), 1u});
    return kTitleHeight + static_cast<double>(rows) * kPortRow + 8.0;
}

QRectF NodeItem::boundingRect() const {
    return QRectF(-kPortRadius - 3.0, -3.0, kNodeWidth + 2.0 * kPortRadius + 6.0, height() + 6.0);
}

QPointF NodeItem::portPos(const QString& port, bool output) const {
    const auto& list = output ? outputs_ : inputs_;
    for (std::size_t i = 0; i < list.size(); ++i) {
        if (list[i].name == port) {
            return {output ? kNodeWidth : 0.0, kTitleHeight + 4.0 + (static_cast<double>(i) + 0.5) * kPortRow};
        }
    }
    return {output ? kNodeWidth : 0.0, kTitleHeight / 2.0};
}

std::optional<PortType> NodeItem::portType(const QString& port, bool output) const {
    for (const auto& p : output ? outputs_ : inputs_)
        if (p.name == port) return p.type;
    return std::nullopt;
}

std::optional<PortRef> NodeItem::portAt(const QPointF& scenePos) const {
    const QPointF local = mapFromScene(scenePos);
    std::optional<PortRef> best;
    double bestDist = kPortHitRadius;
    for (int side = 0; side < 2; ++side) {
        const bool output = side == 1;
        for (const auto& p : output ? outputs_ : inputs_) {
            const QPointF d = local - portPos(p.name, output);
            const double dist = std::hypot(d.x(), d.y());
            if (dist <= bestDist) {
                bestDist = dist;
                best = PortRef{id_, p.name, output};
            }
        }
    }
    return best;
}

void NodeItem::setProblem(const QString& message) {
    if (message == problem_) return;
    problem_ = message;
    setToolTip(problem_.isEmpty() ? QStringLiteral("%1 (%2)\n%3").arg(id_, displayName_, description_)
                                  : QStringLiteral("%1: %2").arg(id_, problem_));
    update();
}

void NodeItem::setPortHints(std::vector<std::pair<PortRef, PortHint>> hints) {
    hints_ = std::move(hints);
    update();
}

void NodeItem::clearPortHints() {
    if (hints_.empty()) return;
    hints_.clear();
    update();
}

PortHint NodeItem::hintOf(const QString& port, bool output) const {
    for (const auto& [ref, hint] : hints_)
        if (ref.port == port && ref.output == output) return hint;
    return PortHint::None;
}

QVariant NodeItem::itemChange(GraphicsItemChange change, const QVariant& value) {
    if (change == ItemPositionChange && snapping) {
        const QPointF p = value.toPointF();
        return QPointF(std::round(p.x() / kGrid) * kGrid, std::round(p.y() / kGrid) * kGrid);
    }
    if (change == ItemPositionHasChanged && onMoved) onMoved();
    return QGraphicsItem::itemChange(change, value);
}

std::vector<PortRef> NodeItem::ports(bool output) const {
    std::vector<PortRef> out;
    for (const auto& p : output ? outputs_ : inputs_) out.push_back({id_, p.name, output});
    return out;
}

void NodeItem::paint(QPainter* painter, const QStyleOptionGraphicsItem* /*option*/, QWidget* /*widget*/) {
    painter->setRenderHint(QPainter::Antialiasing);
    const QRectF body(0.0, 0.0, kNodeWidth, height());
    const bool failing = !problem_.isEmpty();

    // Body and title bar.
    QPainterPath bodyPath;
    bodyPath.addRoundedRect(body, 6.0, 6.0);
    painter->fillPath(bodyPath, QColor(0x34, 0x36, 0x3a));
    QPainterPath titlePath;
    titlePath.setFillRule(Qt::WindingFill);
    titlePath.addRoundedRect(QRectF(0.0, 0.0, kNodeWidth, kTitleHeight), 6.0, 6.0);
    titlePath.addRect(QRectF(0.0, kTitleHeight - 8.0, kNodeWidth, 8.0));
    painter->fillPath(titlePath.simplified(), categoryColor(category_));

    QPen outline(isSelected() ? QColor(0xff, 0xe0, 0x80) : QColor(0x18, 0x18, 0x1a), isSelected() ? 2.0 : 1.0);
    if (failing) outline = QPen(QColor(0xff, 0x50, 0x50), isSelected() ? 3.0 : 2.0);
    painter->setPen(outline);
    painter->setBrush(Qt::NoBrush);
    painter->drawPath(bodyPath);

    // Title: the id, the type on the right.
    QFont titleFont = painter->font();
    titleFont.setPointSizeF(9.5);
    titleFont.setBold(true);
    painter->setFont(titleFont);
    painter->setPen(Qt::white);
    const QRectF titleText(8.0, 0.0, kNodeWidth - 16.0, kTitleHeight);
    const QString idText = QFontMetricsF(titleFont).elidedText(id_, Qt::ElideRight, titleText.width());
    painter->drawText(titleText, Qt::AlignVCenter | Qt::AlignLeft, idText);
    QFont small = titleFont;
    small.setBold(false);
    small.setPointSizeF(8.0);
    painter->setFont(small);
    painter->setPen(QColor(0xe8, 0xe8, 0xe8, 200));
    // The type on the right, in the room the id leaves (left out when there is none).
    const double room = titleText.width() - QFontMetricsF(titleFont).horizontalAdvance(idText) - 10.0;
    if (room > 30.0) {
        painter->drawText(titleText, Qt::AlignVCenter | Qt::AlignRight,
                          QFontMetricsF(small).elidedText(displayName_, Qt::ElideRight, room));
    }

    // Problem badge.
    if (failing) {
        const QRectF badge(kNodeWidth - 16.0, -8.0, 18.0, 18.0);
        painter->setPen(Qt::NoPen);
        painter->setBrush(QColor(0xe0, 0x30, 0x30));
        painter->drawEllipse(badge);
        QFont bf = titleFont;
        bf.setPointSizeF(9.0);
        painter->setFont(bf);
        painter->setPen(Qt::white);
        painter->drawText(badge, Qt::AlignCenter, QStringLiteral("!"));
    }

    // Ports.
    painter->setFont(small);
    for (int side = 0; side < 2; ++side) {
        const bool output = side == 1;
        for (const auto& p : output ? outputs_ : inputs_) {
            const QPointF c = portPos(p.name, output);
            const PortHint hint = hintOf(p.name, output);
            QColor fill = portColor(p.type);
            if (hint == PortHint::Incompatible || hint == PortHint::Refused) fill = fill.darker(260);
            double r = kPortRadius;
            if (hint == PortHint::Target) r += 2.0;
            if (hint == PortHint::Compatible || hint == PortHint::Target) {
                painter->setPen(QPen(QColor(0x9c, 0xff, 0x9c, hint == PortHint::Target ? 255 : 140), 2.0));
                painter->setBrush(Qt::NoBrush);
                painter->drawEllipse(c, r + 4.0, r + 4.0);
            }
            painter->setPen(QPen(QColor(0x10, 0x10, 0x10), 1.5));
            painter->setBrush(fill);
            if (p.multi) {
                painter->drawRoundedRect(QRectF(c.x() - r, c.y() - r, 2.0 * r, 2.0 * r), 2.0, 2.0);
            } else {
                painter->drawEllipse(c, r, r);
            }
            if (hint == PortHint::Refused) {
                painter->setPen(QPen(QColor(0xff, 0x40, 0x40), 2.5));
                painter->drawLine(c + QPointF(-r - 2, -r - 2), c + QPointF(r + 2, r + 2));
                painter->drawLine(c + QPointF(-r - 2, r + 2), c + QPointF(r + 2, -r - 2));
            }
            painter->setPen(QColor(0xd8, 0xd8, 0xd8));
            const QRectF label = output ? QRectF(kNodeWidth / 2.0, c.y() - kPortRow / 2.0, kNodeWidth / 2.0 - 12.0, kPortRow)
                                        : QRectF(12.0, c.y() - kPortRow / 2.0, kNodeWidth / 2.0, kPortRow);
            painter->drawText(label, static_cast<int>(Qt::AlignVCenter | (output ? Qt::AlignRight : Qt::AlignLeft)), p.name);
        }
    }
}

// --- wires ---------------------------------------------------------------------------

WireItem::WireItem(Connection connection, PortType type) : connection_(std::move(connection)), portType_(type) {
    setFlags(ItemIsSelectable);
    setZValue(0.0);
    setToolTip(QStringLiteral("%1.%2 \u2192 %3.%4")
                   .arg(QString::fromStdString(connection_.fromNode), QString::fromStdString(connection_.fromPort),
                        QString::fromStdString(connection_.toNode), QString::fromStdString(connection_.toPort)));
}

QPainterPath WireItem::wirePath(const QPointF& from, const QPointF& to) {
    QPainterPath path(from);
    const double dx = std::max(40.0, std::abs(to.x() - from.x()) * 0.5);
    path.cubicTo(from + QPointF(dx, 0.0), to - QPointF(dx, 0.0), to);
    return path;
}

void WireItem::setEnds(const QPointF& from, const QPointF& to) {
    from_ = from;
    to_ = to;
    setPath(wirePath(from, to));
}

QPainterPath WireItem::shape() const {
    QPainterPathStroker stroker;
    stroker.setWidth(10.0);
    return stroker.createStroke(path());
}

void WireItem::paint(QPainter* painter, const QStyleOptionGraphicsItem* /*option*/, QWidget* /*widget*/) {
    painter->setRenderHint(QPainter::Antialiasing);
    QColor c = portColor(portType_);
    if (isSelected()) {
        painter->setPen(QPen(QColor(0xff, 0xff, 0xff, 160), 6.0));
        painter->drawPath(path());
    }
    painter->setPen(QPen(c, 2.5));
    painter->setBrush(Qt::NoBrush);
    painter->drawPath(path());
}

}  // namespace glint::ui::node_editor
