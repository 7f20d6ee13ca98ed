#pragma once
// The node editor's QGraphicsView: grid background, zoom, pan, keys, and the mouse
// handling that hands wire drags and node moves to its NodeEditor.

#include <QGraphicsView>

namespace glint::ui {
class NodeEditor;
}

namespace glint::ui::node_editor {

class NodeGraphView : public QGraphicsView {
public:
    NodeGraphView(NodeEditor& editor, QGraphicsScene* scene, QWidget* parent);

    // Current zoom (1 = 100%).
    double zoom() const;
    void setZoom(double zoom, const QPointF& anchorScenePos);

protected:
    bool event(QEvent* event) override;
    void drawBackground(QPainter* painter, const QRectF& rect) override;
    void wheelEvent(QWheelEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void contextMenuEvent(QContextMenuEvent* event) override;
    void dragEnterEvent(QDragEnterEvent* event) override;
    void dragMoveEvent(QDragMoveEvent* event) override;
    void dropEvent(QDropEvent* event) override;

private:
    NodeEditor& editor_;
public:
    // True until the user zooms or pans: the view keeps framing every node (new
    // documents, resizes).
    bool autoFrame = true;
private:
    bool panning_ = false;
    QPoint panLast_;
    bool moving_ = false;
};

}  // namespace glint::ui::node_editor
