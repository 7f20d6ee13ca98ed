#pragma once
// The curve editor: the animation curves of the current node (and of the scene), each in
// its own colour, with a legend to show and hide them.
//
// Keys: click to select (Shift adds, Ctrl toggles), drag on empty space to box-select,
// drag keys in time and value (whole frames while "Snap" is on; Shift after pressing
// keeps the drag horizontal or vertical), drag the tangent handles of selected keys
// (an auto key becomes free), Delete removes keys. The toolbar sets the interpolation
// (constant, linear, Bezier) and the tangent mode (auto, free, broken) of the selected
// keys; the fields below it type a key's time and value. F frames the selection, A (or
// Home) everything. The strip at the top is a time ruler: click or drag in it to move the
// current frame (the same frame as the timeline's). Middle-drag or Alt+drag pans; the
// wheel zooms (Shift: time only, Ctrl: value only).
//
// Every change is one DocumentSession edit (a drag is one undo step).

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <QColor>
#include <QPointF>
#include <QWidget>

#include "glint/anim/curve.hpp"
#include "glint/graph/document.hpp"

class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QListWidgetItem;
class QToolButton;

namespace glint::ui {

class DocumentSession;
class CurveEditor;

// One key of one channel: owner (node id, or "" for the scene), channel, key index.
struct CurveKeyRef {
    std::string owner;
    std::string channel;
    std::size_t index = 0;
    auto operator<=>(const CurveKeyRef&) const = default;
};

// One animated channel shown in the editor.
struct CurveChannel {
    std::string owner;
    std::string channel;
    auto operator<=>(const CurveChannel&) const = default;
};

// The colour a channel's curve is drawn in: the one its node type gives the parameter
// (ParamSpec::curveColor: α_v red, α_l orange, β_v green, β_l teal, γ violet, ...), else
// .r/.x/.u red, .g/.y/.v green, .b/.z/.weight blue, others by name.
QColor curveColor(const std::string& channel, const NodeType* type = nullptr);

class CurveView : public QWidget {
    Q_OBJECT
public:
    explicit CurveView(CurveEditor& editor, QWidget* parent = nullptr);

    // Data (frame, value) <-> widget coordinates.
    QPointF toScreen(double frame, double value) const;
    QPointF toData(const QPointF& screen) const;
    // Shows [t0, t1] x [v0, v1] (with a margin).
    void frameRect(double t0, double t1, double v0, double v1);
    double currentFrameX() const;

    static constexpr int kRulerHeight = 20;
    static constexpr int kLabelWidth = 44;

    QSize sizeHint() const override { return {600, 300}; }

protected:
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;
    bool event(QEvent* event) override;

private:
    friend class CurveEditor;
    void applyFrame();
    // The data rectangle last framed; kept framed on resizes until the user pans or zooms.
    std::optional<QRectF> framed_;
    enum class Drag { None, Scrub, Keys, Handle, Box, Pan };

    CurveEditor& editor_;
    // The view: time t0_ at the left of the plot, value v0_ at its bottom, pixels per unit.
    double t0_ = 0.0, v0_ = -0.1, sx_ = 10.0, sy_ = 200.0;
    Drag drag_ = Drag::None;
    QPointF pressScreen_;
    QPointF lastScreen_;
    QPointF boxEnd_;
    QPointF anchor_;   // (time, value) of the key pressed, which snaps to whole frames
    bool additive_ = false;
};

class CurveEditor : public QWidget {
    Q_OBJECT
public:
    explicit CurveEditor(DocumentSession& session, QWidget* parent = nullptr);

    DocumentSession& session() const { return session_; }
    CurveView* view() const { return view_; }

    // --- channels and legend ----------------------------------------------------------
    // The animated channels listed: the current node's, then the scene's.
    const std::vector<CurveChannel>& channels() const { return channels_; }
    // Shown unless hidden in the legend; scene curves start hidden while a node's are listed
    // (their values are on another scale).
    bool isVisible(const CurveChannel& c) const;
    void setChannelVisible(const CurveChannel& c, bool visible);
    QListWidget* legend() const { return legend_; }

    // --- selection ----------------------------------------------------------------------
    const std::set<CurveKeyRef>& selectedKeys() const { return selected_; }
    void setSelectedKeys(std::set<CurveKeyRef> keys);
    // Where a key and its handles are drawn (widget coordinates of view()).
    QPointF keyPos(const CurveKeyRef& key) const;
    QPointF handlePos(const CurveKeyRef& key, bool right) const;

    // --- edits (undoable) ---------------------------------------------------------------
    bool setInterpolation(Interpolation interpolation);
    bool setTangentMode(TangentMode mode);
    bool deleteSelectedKeys();
    // Numeric entry: the selected key's time (one key selected) / every selected key's value.
    bool setSelectedTime(double time);
    bool setSelectedValue(double value);
    // Moves the selected keys by (dt, dv) from where they were when the drag started.
    // `interaction`: see DocumentSession::edit.
    bool moveSelectedKeys(double dt, double dv, std::uint64_t interaction = 0);

    void frameAll();
    void frameSelected();
    void setSnapToFrames(bool on);
    bool snapToFrames() const { return snap_; }

    QString statusMessage() const { return status_; }
    QSize sizeHint() const override { return {640, 320}; }

private:
    friend class CurveView;
    void rebuildChannels();
    void refreshFields();
    void setStatus(const QString& message);
    bool editCurves(const QString& text, const std::map<CurveChannel, Curve>& curves, std::uint64_t interaction = 0);
    const Curve* curveOf(const CurveChannel& c) const;
    // Hit tests in view coordinates.
    std::optional<CurveKeyRef> keyAt(const QPointF& screen) const;
    std::optional<std::pair<CurveKeyRef, bool>> handleAt(const QPointF& screen) const;
    bool hasLeftHandle(const Curve& c, std::size_t i) const;
    bool hasRightHandle(const Curve& c, std::size_t i) const;
    // Drags from the view.
    void beginKeyDrag();
    void beginHandleDrag(const CurveKeyRef& key, bool right);
    void dragHandle(const QPointF& dataPos);
    void boxSelect(const QRectF& screenRect, bool additive);

    DocumentSession& session_;
    CurveView* view_;
    QListWidget* legend_;
    QDoubleSpinBox* timeField_;
    QDoubleSpinBox* valueField_;
    QCheckBox* snapBox_;
    QLabel* statusLabel_;
    std::vector<CurveChannel> channels_;
    std::map<CurveChannel, bool> visibility_;   // the legend's ticks the user changed
    std::string owner_;                         // the node listed ("" = only the scene)
    std::set<CurveKeyRef> selected_;
    bool snap_ = true;
    bool updating_ = false;
    QString status_;
    std::string framedFor_ = "\x01";   // the owner last framed (reframe when it changes)
    std::optional<FrameRange> framedRange_;   // the document's frame range when last framed
    // The drag in progress.
    std::map<CurveChannel, Curve> dragCurves_;
    std::set<CurveKeyRef> dragKeys_;
    std::optional<std::pair<CurveKeyRef, bool>> dragHandle_;
    std::uint64_t dragInteraction_ = 0;
};

}  // namespace glint::ui
