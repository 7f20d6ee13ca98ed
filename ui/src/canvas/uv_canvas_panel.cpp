// The UV canvas panel: the canvas with its tool bars (glint/ui/canvas/uv_canvas.hpp).
#include "glint/ui/canvas/uv_canvas.hpp"

#include <QAction>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QIcon>
#include <QLabel>
#include <QPixmap>
#include <QToolButton>
#include <QVBoxLayout>

#include "glint/error.hpp"
#include "glint/graph/edit_ops.hpp"
#include "glint/ui/document/document_session.hpp"
#include "glint/ui/style.hpp"
#include "glint/ui/tool_strip.hpp"

#include "canvas/uv_canvas_internal.hpp"

namespace glint::ui {

using namespace canvas_detail;

UvCanvasPanel::UvCanvasPanel(DocumentSession* session, QWidget* parent)
    : QWidget(parent), session_(session), canvas_(new UvCanvas(session, this)), toolBar_(new ToolStrip(this)) {
    setObjectName(QStringLiteral("uvCanvasPanel"));
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(0);
    auto* layerBar = new ToolStrip(this);
    layerBar->setObjectName(QStringLiteral("canvasLayerBar"));
    toolBar_->setObjectName(QStringLiteral("canvasToolBar"));
    layout->addWidget(toolBar_);
    layout->addWidget(layerBar);
    layout->addWidget(canvas_, 1);

    selectAction_ = toolBar_->addAction(tr("Select"));
    selectAction_->setCheckable(true);
    selectAction_->setChecked(true);
    selectAction_->setToolTip(tr("Select and drag points (V)"));
    drawAction_ = toolBar_->addAction(tr("Draw"));
    drawAction_->setCheckable(true);
    drawAction_->setToolTip(tr("Draw a new outline by clicking points (P)"));
    connect(selectAction_, &QAction::triggered, this, [this] { canvas_->setTool(UvCanvas::Tool::Select); });
    connect(drawAction_, &QAction::triggered, this, [this] { canvas_->setTool(UvCanvas::Tool::Draw); });
    connect(canvas_, &UvCanvas::toolChanged, this, [this](UvCanvas::Tool t) {
        selectAction_->setChecked(t == UvCanvas::Tool::Select);
        drawAction_->setChecked(t == UvCanvas::Tool::Draw);
    });
    QAction* snap = toolBar_->addAction(tr("Snap"));
    snap->setCheckable(true);
    snap->setToolTip(tr("Snap points to the grid (1/64 u, 1/32 v)"));
    connect(snap, &QAction::toggled, canvas_, &UvCanvas::setSnapToGrid);
    QAction* frame = toolBar_->addAction(tr("Frame"));
    frame->setToolTip(tr("Fit the canvas (Home)"));
    connect(frame, &QAction::triggered, canvas_, &UvCanvas::frameAll);
    toolBar_->addSeparator();
    QAction* key = toolBar_->addAction(tr("Key points"));
    key->setObjectName(QStringLiteral("keyPointsAction"));
    key->setToolTip(tr("Key the selected points' u and v at the current frame (K)"));
    connect(key, &QAction::triggered, canvas_, [this] { canvas_->keySelectedPoints(); });
    QAction* smooth = toolBar_->addAction(tr("Corner/Smooth"));
    smooth->setToolTip(tr("Toggle the selected points between corner and smooth (C)"));
    connect(smooth, &QAction::triggered, canvas_, &UvCanvas::toggleSmooth);
    const auto coordBox = [&](const char* name, double lo, double hi, const QString& tip) {
        auto* b = new QDoubleSpinBox(layerBar);
        b->setObjectName(QString::fromLatin1(name));
        b->setRange(lo, hi);
        b->setDecimals(4);
        b->setSingleStep(1.0 / 64.0);
        b->setKeyboardTracking(false);
        b->setToolTip(tip);
        return b;
    };
    layerBar->addWidget(new QLabel(tr(" Layer "), layerBar));
    layerBox_ = new QComboBox(layerBar);
    layerBox_->setObjectName(QStringLiteral("layerBox"));
    layerBox_->setMinimumContentsLength(10);
    layerBar->addWidget(layerBox_);
    connect(layerBox_, &QComboBox::activated, this, [this](int i) {
        if (!updating_) session_->setCurrentNode(layerBox_->itemData(i).toString());
    });
    QAction* add = layerBar->addAction(tr("+ Layer"));
    add->setObjectName(QStringLiteral("addLayer"));
    add->setToolTip(tr("Add a highlight layer to the guide sphere, with the current layer's α, β"));
    layerBar->addSeparator();
    layerBar->addWidget(new QLabel(tr(" u "), layerBar));
    uBox_ = coordBox("pointU", -2.0, 3.0, tr("u of the selected point (of the selection's centre): 0.5 is the front; past 0 or 1 wraps"));
    layerBar->addWidget(uBox_);
    layerBar->addWidget(new QLabel(tr(" v "), layerBar));
    vBox_ = coordBox("pointV", 0.0, 1.0, tr("v of the selected point (of the selection's centre), 0 bottom to 1 top"));
    layerBar->addWidget(vBox_);
    connect(uBox_, &QDoubleSpinBox::valueChanged, this, [this](double u) {
        if (!updating_) canvas_->setSelectionPosition(u, std::nullopt);
    });
    connect(vBox_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
        if (!updating_) canvas_->setSelectionPosition(std::nullopt, v);
    });
    layerBar->addWidget(new QLabel(tr(" Weight "), layerBar));
    weightBox_ = new QDoubleSpinBox(layerBar);
    weightBox_->setObjectName(QStringLiteral("pointWeight"));
    weightBox_->setRange(-limits::kMaxPointWeight, limits::kMaxPointWeight);
    weightBox_->setDecimals(3);
    weightBox_->setSingleStep(0.1);
    weightBox_->setKeyboardTracking(false);
    weightBox_->setToolTip(tr("Motion weight of the selected points: drawn at c + w (du, dv)"));
    layerBar->addWidget(weightBox_);
    connect(weightBox_, &QDoubleSpinBox::valueChanged, this, [this](double w) {
        if (!updating_) canvas_->setSelectionWeight(w);
    });
    connect(add, &QAction::triggered, this, [this] {
        std::string id, origin;
        const std::string from = canvas_->layerId().toStdString();
        try {
            session_->edit(tr("Add layer"), [&](Document& d) { id = addHighlightLayer(d, "highlight", from, &origin); });
        } catch (const InputError& e) {
            emit canvas_->statusMessage(QString::fromStdString(e.diagnostics().front().format()));
            return;
        }
        const QString note = tr("New layer: %1").arg(QString::fromStdString(origin));
        session_->setLayerNote(QString::fromStdString(id), note);
        session_->setCurrentNode(QString::fromStdString(id));
        emit canvas_->statusMessage(tr("Added %1 — %2").arg(QString::fromStdString(id), note));
        canvas_->setTool(UvCanvas::Tool::Draw);
    });

    connect(session_, &DocumentSession::documentChanged, this, [this] {
        refreshLayers();
        refreshWeight();
    });
    connect(session_, &DocumentSession::currentNodeChanged, this, [this] { refreshLayers(); });
    connect(canvas_, &UvCanvas::selectionChanged, this, [this] { refreshWeight(); });
    refreshLayers();
    refreshWeight();
}

void UvCanvasPanel::refreshLayers() {
    updating_ = true;
    layerBox_->clear();
    const auto ids = highlightLayers(session_->document());
    for (std::size_t i = 0; i < ids.size(); ++i) {
        QPixmap swatch(12, 12);
        swatch.fill(layerColour(static_cast<int>(i)));
        layerBox_->addItem(QIcon(swatch), QString::fromStdString(ids[i]), QString::fromStdString(ids[i]));
    }
    layerBox_->setCurrentIndex(layerBox_->findData(canvas_->layerId()));
    updating_ = false;
}

void UvCanvasPanel::refreshWeight() {
    updating_ = true;
    const auto& sel = canvas_->selection();
    weightBox_->setEnabled(!sel.empty());
    uBox_->setEnabled(!sel.empty());
    vBox_->setEnabled(!sel.empty());
    if (const auto at = canvas_->selectionPosition()) {
        uBox_->setValue(at->x);
        vBox_->setValue(at->y);
    } else {
        // Nothing selected: the greyed fields show no value rather than an old one.
        uBox_->clear();
        vBox_->clear();
    }
    if (!sel.empty()) {
        const Shape s = canvas_->layerShape();
        const auto [o, i] = *sel.begin();
        weightBox_->setValue(s.outlines[static_cast<std::size_t>(o)].points[static_cast<std::size_t>(i)].weight);
    } else {
        weightBox_->clear();
    }
    updating_ = false;
}

}  // namespace glint::ui
