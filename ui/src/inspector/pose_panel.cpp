// The inspector's Poses section (glint/ui/inspector/pose_panel.hpp).
#include "glint/ui/inspector/pose_panel.hpp"

#include <QCheckBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "glint/error.hpp"
#include "glint/graph/pose_fit.hpp"
#include "glint/ui/document/document_helpers.hpp"
#include "glint/ui/document/document_session.hpp"
#include "glint/ui/document/pose_edits.hpp"

namespace glint::ui {

QString fitCurrentLayer(DocumentSession& session, bool pointWeights, bool key, bool* ok) {
    if (ok) *ok = false;
    const std::string layer = editedLayer(session.document(), session.currentNode().toStdString());
    if (layer.empty()) return QObject::tr("Fit: no highlight layer");
    FitOptions options;
    options.pointWeights = pointWeights;
    try {
        const PoseFit fit = fitLayerToPoses(session, layer, options, key);
        const QString report = QString::fromStdString(describeFit(fit));
        session.setFitReport(QString::fromStdString(layer), report);
        if (ok) *ok = true;
        return QObject::tr("Fitted %1: %2").arg(QString::fromStdString(layer), report.section(QLatin1Char('\n'), 0, 0));
    } catch (const InputError& e) {
        return QObject::tr("Fit: %1").arg(QString::fromStdString(e.diagnostics().front().message));
    }
}

PosePanel::PosePanel(DocumentSession* session, std::string layer, QWidget* parent)
    : QWidget(parent), session_(session), layer_(std::move(layer)) {
    setObjectName(QStringLiteral("posePanel"));
    auto* v = new QVBoxLayout(this);
    v->setContentsMargins(0, 0, 0, 0);
    v->setSpacing(4);
    summary_ = new QLabel(this);
    summary_->setObjectName(QStringLiteral("poseSummary"));
    summary_->setWordWrap(true);
    v->addWidget(summary_);
    table_ = new QTableWidget(0, 4, this);
    table_->setObjectName(QStringLiteral("poseTable"));
    table_->setHorizontalHeaderLabels({tr("#"), tr("view az, el"), tr("light az, el"), tr("residual")});
    table_->verticalHeader()->hide();
    table_->horizontalHeader()->setStretchLastSection(true);
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    table_->setSelectionBehavior(QAbstractItemView::SelectRows);
    table_->setSelectionMode(QAbstractItemView::SingleSelection);
    table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    table_->setMaximumHeight(140);
    table_->setToolTip(tr("The layer's poses: the view and light around O, and how far (canvas units) the layer's "
                          "weights now put the grabbed spot from where it was posed. Double-click: look from that view."));
    v->addWidget(table_);
    auto* options = new QHBoxLayout;
    pointWeights_ = new QCheckBox(tr("Point weights"), this);
    pointWeights_->setObjectName(QStringLiteral("fitPointWeights"));
    pointWeights_->setToolTip(tr("Also fit the motion weights of the points the poses grab: the shape changes with the view"));
    key_ = new QCheckBox(tr("Key"), this);
    key_->setObjectName(QStringLiteral("fitKey"));
    key_->setToolTip(tr("Key the fitted values at the current frame (otherwise nothing is keyed: static values are set, "
                        "an animated value is left changed, not keyed)"));
    options->addWidget(pointWeights_);
    options->addWidget(key_);
    options->addStretch(1);
    v->addLayout(options);
    // Two rows of two: one row of four is wider than the inspector at 1280 wide.
    auto* buttons = new QGridLayout;
    fit_ = new QPushButton(tr("Fit α, β"), this);
    fit_->setObjectName(QStringLiteral("fitPoses"));
    fit_->setToolTip(tr("Solve α_v, α_l, β_v, β_l in [0, 1] so the highlight goes through every pose (Ctrl+Shift+F)"));
    view_ = new QPushButton(tr("View"), this);
    view_->setObjectName(QStringLiteral("poseView"));
    view_->setToolTip(tr("Look from the selected pose's view"));
    remove_ = new QPushButton(tr("Delete"), this);
    remove_->setObjectName(QStringLiteral("poseDelete"));
    clear_ = new QPushButton(tr("Clear"), this);
    clear_->setObjectName(QStringLiteral("poseClear"));
    buttons->addWidget(fit_, 0, 0);
    buttons->addWidget(view_, 0, 1);
    buttons->addWidget(remove_, 1, 0);
    buttons->addWidget(clear_, 1, 1);
    v->addLayout(buttons);
    report_ = new QLabel(this);
    report_->setObjectName(QStringLiteral("fitReport"));
    report_->setWordWrap(true);
    report_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    report_->setStyleSheet(QStringLiteral("color: #b8bcc8;"));
    v->addWidget(report_);

    connect(fit_, &QPushButton::clicked, this, [this] { fit(); });
    const auto selectedPose = [this]() -> int {
        const auto rows = table_->selectionModel()->selectedRows();
        return rows.isEmpty() ? -1 : rows.front().row();
    };
    const auto lookFrom = [this](int row) {
        const Node* n = session_->document().findNode(layer_);
        if (n && row >= 0 && static_cast<std::size_t>(row) < n->poses.size())
            session_->requestViewFrom(n->poses[static_cast<std::size_t>(row)].eye);
    };
    connect(view_, &QPushButton::clicked, this, [=] { lookFrom(selectedPose()); });
    connect(table_, &QTableWidget::cellDoubleClicked, this, [=](int row, int) { lookFrom(row); });
    connect(remove_, &QPushButton::clicked, this, [=, this] {
        if (const int row = selectedPose(); row >= 0) removePose(*session_, layer_, static_cast<std::size_t>(row));
    });
    connect(clear_, &QPushButton::clicked, this, [this] { clearPoses(*session_, layer_); });
    connect(table_, &QTableWidget::itemSelectionChanged, this, [=, this] {
        view_->setEnabled(selectedPose() >= 0);
        remove_->setEnabled(selectedPose() >= 0);
    });
    connect(session_, &DocumentSession::documentChanged, this, [this] { refresh(); });
    connect(session_, &DocumentSession::currentFrameChanged, this, [this] { refresh(); });
    connect(session_, &DocumentSession::pendingChanged, this, [this] { refresh(); });
    refresh();
}

bool PosePanel::fit() {
    session_->setCurrentNode(QString::fromStdString(layer_));
    bool ok = false;
    const QString text = fitCurrentLayer(*session_, pointWeights_->isChecked(), key_->isChecked(), &ok);
    if (!ok) report_->setText(text);
    emit statusMessage(text);
    refresh();
    return ok;
}

void PosePanel::refresh() {
    const Node* node = session_->document().findNode(layer_);
    if (!node) return;
    const std::size_t n = node->poses.size();
    if (!node->foreignPoses.empty() && n == 0)
        summary_->setText(tr("<b>Poses</b>: kept from a later Glint (a format this one doesn't read); Clear to pose anew"));
    else if (n == 0)
        summary_->setText(tr("<b>Poses</b>: none. With the preview's Pose tool (P), drag the highlight on the hair to "
                             "where it should be; pose from two or more views, then Fit."));
    else
        summary_->setText(n == 1 ? tr("<b>Poses</b>: 1 — pose from another view too, then Fit")
                                 : tr("<b>Poses</b>: %1 — Fit solves α, β through them").arg(n));
    std::vector<PoseResidual> residuals;
    try {
        residuals = poseResiduals(session_->displayedDocument(), layer_, session_->evalContext());
    } catch (const std::exception&) {
    }
    const int selected = table_->currentRow();
    table_->setRowCount(static_cast<int>(n));
    for (std::size_t i = 0; i < n; ++i) {
        const auto cell = [&](int col, const QString& text) {
            auto* item = new QTableWidgetItem(text);
            item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
            table_->setItem(static_cast<int>(i), col, item);
        };
        cell(0, QString::number(i + 1));
        if (i < residuals.size()) {
            const PoseResidual& r = residuals[i];
            cell(1, QStringLiteral("%1°, %2°").arg(r.viewAzimuth, 0, 'f', 1).arg(r.viewElevation, 0, 'f', 1));
            cell(2, QStringLiteral("%1°, %2°").arg(r.lightAzimuth, 0, 'f', 1).arg(r.lightElevation, 0, 'f', 1));
            cell(3, QString::number(r.distance, 'f', 4));
            table_->item(static_cast<int>(i), 3)->setToolTip(
                tr("Δu %1  Δv %2 at frame %3").arg(r.du, 0, 'f', 4).arg(r.dv, 0, 'f', 4).arg(node->poses[i].frame));
        } else {
            for (int c = 1; c < 4; ++c) cell(c, QStringLiteral("—"));
        }
    }
    if (selected >= 0 && selected < table_->rowCount()) table_->selectRow(selected);
    table_->setVisible(n > 0);
    fit_->setEnabled(n >= 2);
    view_->setEnabled(table_->currentRow() >= 0);
    remove_->setEnabled(table_->currentRow() >= 0);
    clear_->setEnabled(n > 0 || !node->foreignPoses.empty());
    const QString report = session_->fitReport(QString::fromStdString(layer_));
    if (!report.isEmpty()) report_->setText(tr("Last fit: %1").arg(report));
}

}  // namespace glint::ui
