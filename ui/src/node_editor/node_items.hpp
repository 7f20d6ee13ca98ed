#pragma once
// The graphics items of the node editor: one NodeItem per document node (title, typed
// ports, problem marker) and one WireItem per connection. They only draw and hit-test;
// every change goes through NodeEditor, which turns it into a DocumentSession edit.

#include <functional>
#include <optional>
#include <vector>

#include <QColor>
#include <QGraphicsItem>
#include <QGraphicsPathItem>
#include <QString>

#include "glint/graph/document.hpp"

namespace glint::ui::node_editor {

// The colour of a port type (and of the wires carrying it).
QColor portColor(PortType type);
// The title-bar colour of a node type category.
QColor categoryColor(const QString& category);

inline constexpr double kGrid = 20.0;         // snapping grid, scene units
inline constexpr double kNodeWidth = 180.0;
inline constexpr double kTitleHeight = 26.0;
inline constexpr double kPortRow = 22.0;
inline constexpr double kPortRadius = 6.0;
inline constexpr double kPortHitRadius = 11.0;

// How a port looks while a wire is dragged.
enum class PortHint { None, Compatible, Incompatible, Target, Refused };

struct PortRef {
    QString node;
    QString port;
    bool output = false;
    bool operator==(const PortRef&) const = default;
};

class NodeItem : public QGraphicsItem {
public:
    enum { Type = UserType + 601 };
    NodeItem(const Node& node, const NodeType* type);

    int type() const override { return Type; }
    QRectF boundingRect() const override;
    void paint(QPainter* painter, const QStyleOptionGraphicsItem* option, QWidget* widget) override;

    const QString& id() const { return id_; }
    // Refreshes the id, type and ports shown.
    void setNode(const Node& node, const NodeType* type);

    // Port centres in item coordinates, and the port at a scene point (within the hit radius).
    QPointF portPos(const QString& port, bool output) const;
    std::optional<PortRef> portAt(const QPointF& scenePos) const;
    std::optional<PortType> portType(const QString& port, bool output) const;

    // A problem found when evaluating (red outline, "!" badge and tooltip); empty = none.
    void setProblem(const QString& message);
    const QString& problem() const { return problem_; }

    void setPortHints(std::vector<std::pair<PortRef, PortHint>> hints);
    void clearPortHints();

    // The ports of one side, in order.
    std::vector<PortRef> ports(bool output) const;

    bool snapping = true;
    // Called after the item moved (the editor makes the wires follow).
    std::function<void()> onMoved;

protected:
    QVariant itemChange(GraphicsItemChange change, const QVariant& value) override;

private:
    struct Port {
        QString name;
        PortType type;
        bool multi;
        QString description;
    };
    PortHint hintOf(const QString& port, bool output) const;
    double height() const;

    QString id_;
    QString typeName_;
    QString displayName_;
    QString category_;
    QString description_;
    std::vector<Port> inputs_;
    std::vector<Port> outputs_;
    QString problem_;
    std::vector<std::pair<PortRef, PortHint>> hints_;
};

class WireItem : public QGraphicsPathItem {
public:
    enum { Type = UserType + 602 };
    WireItem(Connection connection, PortType type);
    int type() const override { return Type; }
    const Connection& connection() const { return connection_; }
    // Recomputes the curve between the two port positions (scene coordinates).
    void setEnds(const QPointF& from, const QPointF& to);
    const QPointF& fromPos() const { return from_; }
    const QPointF& toPos() const { return to_; }
    void paint(QPainter* painter, const QStyleOptionGraphicsItem* option, QWidget* widget) override;
    QPainterPath shape() const override;

    static QPainterPath wirePath(const QPointF& from, const QPointF& to);

private:
    Connection connection_;
    PortType portType_;
    QPointF from_, to_;
};

}  // namespace glint::ui::node_editor
