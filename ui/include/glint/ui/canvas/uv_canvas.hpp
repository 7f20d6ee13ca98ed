#pragma once
// The UV canvas: the guide sphere's 2:1 texture space (DESIGN.md, "Texture space"), where
// the artist draws and edits the outlines of the highlight layers.
//
// Shows a grid with the front/back/left/right/top/bottom labels, every layer's mask
// underneath in its colour, the outlines of the edited layer with their control points,
// ghost copies one turn to the left and right (the mask wraps in u), and, dashed, each
// layer's outline shifted by its current (du, dv) — where the highlight is right now for
// the preview's camera and light.
//
// Edits go through DocumentSession::edit; a drag is one undo step. The edited layer is
// the session's current node when it is a highlight, the highlight its chain starts from
// when it is a layer operation, else the document's first highlight.
//
// When the current node is a rotate, scale or split operation (docs/operations.md) the
// canvas shows its gizmo: the pivot as a handle where the shape is drawn (and, faint,
// where it is for the layer's current shift), a line from it along the angle in the
// isotropic frame (2u, v) with a knob at its end (split: the cut line across, with its
// two gap edges). Dragging the pivot or the knob edits pivot_u/pivot_v or angle, one
// undo step per drag; an animated channel follows the inspector's rule (a key at this
// frame moves; otherwise the value is pending, "changed, not keyed").

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include <QFont>
#include <QImage>
#include <QWidget>

#include <glm/vec2.hpp>

#include "glint/bake/operation.hpp"
#include "glint/graph/document.hpp"
#include "glint/ui/document/document_helpers.hpp"
#include "glint/shape/shape.hpp"

class QComboBox;
class QDoubleSpinBox;
class QPainter;
class QAction;

namespace glint::ui {

class DocumentSession;
class ToolStrip;

class UvCanvas : public QWidget {
    Q_OBJECT
public:
    enum class Tool { Select, Draw };
    // (outline index, point index) in the edited layer's shape.
    using PointRef = std::pair<int, int>;

    explicit UvCanvas(DocumentSession* session, QWidget* parent = nullptr);
    ~UvCanvas() override;

    Tool tool() const { return tool_; }
    void setTool(Tool tool);
    bool snapToGrid() const { return snap_; }
    void setSnapToGrid(bool on);
    // Grid step for snapping and drawing: 1/32 of the canvas height (v), 1/64 in u.
    static constexpr double kGridV = 1.0 / 32.0;
    static constexpr double kGridU = 1.0 / 64.0;

    // Canvas <-> widget coordinates (v up; u across twice the height).
    QPointF toWidget(const glm::dvec2& uv) const;
    glm::dvec2 toUv(const QPointF& p) const;
    void frameAll();           // fit [0, 1] x [0, 1] with a margin
    void zoomBy(double factor, const QPointF& about);

    // The highlight node edited (empty: none in the document).
    QString layerId() const;
    // Its static shape (what is edited), empty when there is no layer.
    Shape layerShape() const;

    const std::set<PointRef>& selection() const { return selection_; }
    void setSelection(std::set<PointRef> selection);
    void selectAll();
    void clearSelection();
    // Edits of the selection; each is one undo step unless `interaction` is given.
    void deleteSelection();
    // Keys u and v (and weight, when animated) of the selected points at the current
    // frame, with the values shown (one undo step); returns how many points.
    int keySelectedPoints();
    // The key state of a point of the edited layer, as the inspector names it: "none",
    // "animated", "keyed" (a key at this frame), "changed" (moved, not keyed); "" for none.
    QString pointKeyState(const PointRef& point) const;
    void toggleSmooth();
    void setSelectionWeight(double weight);
    void moveSelection(const glm::dvec2& delta, std::uint64_t interaction = 0);
    void rotateSelection(double degrees, std::uint64_t interaction = 0);
    void scaleSelection(double factor, std::uint64_t interaction = 0);
    // The selected point's (u, v), or the selection's centre; absent with no selection.
    std::optional<glm::dvec2> selectionPosition() const;
    // Moves the selection so that its position has this u and/or v (one undo step).
    void setSelectionPosition(std::optional<double> u, std::optional<double> v);
    // The outline being drawn (Draw tool), in canvas coordinates.
    const std::vector<glm::dvec2>& pendingOutline() const { return drawing_; }
    bool closePendingOutline();   // adds it as an outline (needs 3 points); false if it can't
    void cancelPendingOutline();
    // Inserts a point on edge (point, point + 1) of an outline at `uv`.
    void insertPoint(int outline, int afterPoint, const glm::dvec2& uv);

    // The operation gizmo's handles in widget coordinates: the pivot (as set, where the
    // shape is drawn) and the angle knob; absent when the current node has no gizmo.
    std::optional<QPointF> gizmoPivotPos() const;
    std::optional<QPointF> gizmoAnglePos() const;
    // The gizmo's amount handle, where the operation puts it (a scale's axis end: drag
    // along the axis; a split's gap edge: drag across the cut); none for rotate.
    std::optional<QPointF> gizmoAmountPos() const;
    // The knob's distance from the pivot, in pixels.
    static constexpr double kGizmoArm = 72.0;
    // The read-out along the bottom, as last painted.
    QString hudText() const { return hud_; }

signals:
    void selectionChanged();
    void toolChanged(glint::ui::UvCanvas::Tool tool);
    void statusMessage(const QString& text);

protected:
    void paintEvent(QPaintEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;

private:
    enum class Drag { None, Points, Box, Pan, Modal, GizmoPivot, GizmoAngle, GizmoAmount };
    enum class Modal { None, Grab, Rotate, Scale };
    struct LayerView;
    // The current node's operation gizmo: its values as shown (pending ones included).
    // The operation's gizmo (glint/bake/operation.hpp), its values in `values`.
    struct Gizmo {
        std::string node;
        const OperationType* type = nullptr;
        LayerOp values;
        glm::dvec2 pivot{0.5};
        double angle = 0.0;
    };
    std::optional<Gizmo> gizmo() const;
    // Sets channels of an operation node by the inspector's rule: a static parameter is
    // set, an animated channel with a key at the current frame moves the key, one without
    // gets a pending value. One undo step with `interaction`.
    void setOperationChannels(const std::string& node, const std::vector<std::pair<std::string, double>>& values,
                              const QString& text, std::uint64_t interaction);
    void paintGizmo(QPainter& p, const Gizmo& g, const std::optional<glm::dvec2>& shift) const;
    // The value of the gizmo's amount for its handle dragged to `p` (snapped, in range).
    std::optional<double> gizmoAmountFor(const Gizmo& g, const QPointF& p) const;

    std::vector<LayerView> layers() const;
    glm::dvec2 snapped(const glm::dvec2& uv) const;
    std::optional<PointRef> pointAt(const QPointF& p, const Shape& shape) const;
    std::optional<std::pair<int, int>> edgeAt(const QPointF& p, const Shape& shape) const;
    std::optional<std::pair<QString, PointRef>> otherLayerPointAt(const QPointF& p) const;
    glm::dvec2 selectionCentre(const Shape& shape) const;
    // Replaces the edited layer's shape (creating a layer when there is none).
    void editShape(const QString& text, const std::function<void(Shape&)>& fn, std::uint64_t interaction = 0);
    void applyTransform(const QString& text, const std::function<glm::dvec2(const glm::dvec2&)>& map,
                        std::uint64_t interaction);
    void pruneSelection();
    void startModal(Modal modal);
    void updateModal(const QPointF& mouse);
    void endModal(bool accept);

    DocumentSession* session_;
    Tool tool_ = Tool::Select;
    bool snap_ = false;
    double scale_ = 200.0;   // pixels per unit of v
    QPointF origin_;         // widget position of (u, v) = (0, 0)
    bool framed_ = false;

    std::set<PointRef> selection_;
    std::vector<glm::dvec2> drawing_;
    QPointF mouse_;
    Drag drag_ = Drag::None;
    QPointF pressPos_;
    glm::dvec2 pressUv_{0.0};
    std::optional<PointRef> dragAnchor_;
    Shape dragStartShape_;
    std::uint64_t interaction_ = 0;
    std::set<PointRef> boxStartSelection_;
    Modal modal_ = Modal::None;
    std::optional<Gizmo> gizmoStart_;   // the gizmo when its drag began

    // The coloured image of a layer's mask (from the session's MaskStore), redrawn when
    // the mask's revision or the colour changes.
    struct MaskCache {
        std::uint64_t revision = 0;
        QRgb colour = 0;
        QImage image;          // the stored rows, v up
        int rowBegin = 0;      // of the rows, in texels of kCanvasMaskHeight
        int rows = 0;          // 0: an empty mask
    };
    const MaskCache& maskImage(const QString& id, const Shape& shape, double softness, const QColor& colour) const;
    // The widget rectangle of the texture-space box [u0, u1] x [v0, v1].
    QRectF uvRect(double u0, double v0, double u1, double v1) const;
    mutable std::map<QString, MaskCache> masks_;
    // What doesn't change while editing (fills under the masks; grid and labels over
    // them), for one view of the canvas.
    struct Backdrop {
        QImage under, over;
        QSize size;
        qreal dpr = 0.0;
        double scale = 0.0;
        QPointF origin;
        bool snap = false;
        QFont font;
    };
    void updateBackdrop() const;
    mutable Backdrop backdrop_;
    QString hud_;
};

// The canvas with its tool bar: tools, snapping, layer picker, new layer, corner/smooth,
// the selection's motion weight, and frame.
class UvCanvasPanel : public QWidget {
    Q_OBJECT
public:
    explicit UvCanvasPanel(DocumentSession* session, QWidget* parent = nullptr);
    UvCanvas* canvas() const { return canvas_; }
    ToolStrip* toolBar() const { return toolBar_; }

private:
    void refreshLayers();
    void refreshWeight();

    DocumentSession* session_;
    UvCanvas* canvas_;
    ToolStrip* toolBar_;
    QComboBox* layerBox_;
    QDoubleSpinBox* weightBox_;
    QDoubleSpinBox* uBox_;
    QDoubleSpinBox* vBox_;
    QAction* selectAction_;
    QAction* drawAction_;
    bool updating_ = false;
};

}  // namespace glint::ui
