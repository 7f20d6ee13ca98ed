#include "glint/ui/animation/curve_editor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QListWidget>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QPixmap>
#include <QSplitter>
#include <QToolButton>
#include <QVBoxLayout>
#include <QWheelEvent>

#include "glint/ui/document/document_session.hpp"
#include "glint/ui/tool_strip.hpp"

namespace glint::ui {

namespace {

constexpr double kKeyHit = 7.0;
constexpr int kBottomMargin = 6;

QString qs(const std::string& s) { return QString::fromStdString(s); }

bool endsWith(const std::string& s, const char* suffix) {
    const std::string suf(suffix);
    return s.size() >= suf.size() && s.compare(s.size() - suf.size(), suf.size(), suf) == 0;
}

// 1, 2, 5 x 10^k: the smallest step at least `minPx` pixels long at `pxPerUnit`.
double niceStep(double pxPerUnit, double minPx) {
    const double raw = minPx / std::max(pxPerUnit, 1e-12);
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * p >= raw) return m * p;
    return 10.0 * p;
}

QString numberLabel(double v, double step) {
    if (std::abs(v) < step * 1e-6) v = 0.0;   // no "-0.0"
    const int decimals = std::clamp(static_cast<int>(std::ceil(-std::log10(step))), 0, 6);
    return QString::number(v, 'f', decimals);
}

}  // namespace

QColor curveColor(const std::string& channel, const NodeType* type) {
    // The colour the node type gives the parameter (ParamSpec::curveColor).
    if (const ParamSpec* spec = type ? type->param(channel) : nullptr; spec && spec->curveColor) {
        const std::uint32_t rgb = *spec->curveColor;
        return QColor(static_cast<int>((rgb >> 16) & 0xffu), static_cast<int>((rgb >> 8) & 0xffu),
                      static_cast<int>(rgb & 0xffu));
    }
    if (endsWith(channel, ".r") || endsWith(channel, ".x") || endsWith(channel, ".u")) return QColor(0xf0, 0x60, 0x60);
    if (endsWith(channel, ".g") || endsWith(channel, ".y") || endsWith(channel, ".v")) return QColor(0x70, 0xe0, 0x70);
    if (endsWith(channel, ".b") || endsWith(channel, ".z") || endsWith(channel, ".weight")) return QColor(0x70, 0x90, 0xff);
    const auto h = static_cast<int>(qHash(qs(channel)) % 360u);
    return QColor::fromHsv(h, 150, 240);
}

// --- view --------------------------------------------------------------------------------

CurveView::CurveView(CurveEditor& editor, QWidget* parent) : QWidget(parent), editor_(editor) {
    setObjectName(QStringLiteral("curveView"));
    setFocusPolicy(Qt::StrongFocus);
    setMouseTracking(true);
    setMinimumSize(200, 120);
}

QPointF CurveView::toScreen(double frame, double value) const {
    return {kLabelWidth + (frame - t0_) * sx_, height() - kBottomMargin - (value - v0_) * sy_};
}

QPointF CurveView::toData(const QPointF& s) const {
    return {t0_ + (s.x() - kLabelWidth) / sx_, v0_ + (height() - kBottomMargin - s.y()) / sy_};
}

double CurveView::currentFrameX() const { return toScreen(editor_.session().currentFrame(), 0.0).x(); }

void CurveView::frameRect(double t0, double t1, double v0, double v1) {
    if (t1 - t0 < 2.0) {
        const double c = (t0 + t1) / 2.0;
        t0 = c - 1.0;
        t1 = c + 1.0;
    }
    if (v1 - v0 < 1e-3) {
        const double c = (v0 + v1) / 2.0;
        const double half = std::max(0.5, std::abs(c) * 0.25);
        v0 = c - half;
        v1 = c + half;
    }
    framed_ = QRectF(QPointF(t0, v0), QPointF(t1, v1));
    applyFrame();
}

void CurveView::applyFrame() {
    if (!framed_) return;
    const double t0 = framed_->left(), v0 = framed_->top();
    const double dt = framed_->width(), dv = framed_->height();
    const double w = std::max(50, width() - kLabelWidth);
    const double h = std::max(50, height() - kRulerHeight - kBottomMargin);
    sx_ = w / (dt * 1.12);
    sy_ = h / (dv * 1.24);
    t0_ = t0 - dt * 0.06;
    v0_ = v0 - dv * 0.12;
    update();
}

void CurveView::resizeEvent(QResizeEvent* event) {
    QWidget::resizeEvent(event);
    applyFrame();
}

bool CurveView::event(QEvent* event) {
    if (event->type() == QEvent::ShortcutOverride) {
        auto* k = static_cast<QKeyEvent*>(event);
        const auto mods = k->modifiers() & ~Qt::KeypadModifier;
        if (mods == Qt::NoModifier &&
            (k->key() == Qt::Key_Delete || k->key() == Qt::Key_Backspace || k->key() == Qt::Key_F ||
             k->key() == Qt::Key_A || k->key() == Qt::Key_Home)) {
            event->accept();
            return true;
        }
    }
    return QWidget::event(event);
}

void CurveView::keyPressEvent(QKeyEvent* event) {
    switch (event->key()) {
        case Qt::Key_Delete:
        case Qt::Key_Backspace: editor_.deleteSelectedKeys(); return;
        case Qt::Key_F: editor_.frameSelected(); return;
        case Qt::Key_A:
        case Qt::Key_Home: editor_.frameAll(); return;
        default: QWidget::keyPressEvent(event);
    }
}

void CurveView::paintEvent(QPaintEvent* /*event*/) {
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    const QRectF plot(kLabelWidth, kRulerHeight, width() - kLabelWidth, height() - kRulerHeight);
    p.fillRect(rect(), QColor(0x1f, 0x20, 0x23));
    p.fillRect(plot, QColor(0x26, 0x27, 0x2a));
    const Document& doc = editor_.session().document();

    // The shot's range.
    const FrameRange range = doc.frameRange();
    const double rx0 = std::max(plot.left(), toScreen(range.start, 0).x());
    const double rx1 = std::min(plot.right(), toScreen(range.end, 0).x());
    if (rx1 > rx0) p.fillRect(QRectF(rx0, plot.top(), rx1 - rx0, plot.height()), QColor(0x2c, 0x2e, 0x33));

    QFont small = font();
    small.setPointSizeF(8.0);
    p.setFont(small);
    // Time grid and ruler labels.
    const double tStep = std::max(1.0, niceStep(sx_, 50.0));
    const QPointF d0 = toData(plot.topLeft()), d1 = toData(plot.bottomRight());
    for (double t = std::ceil(d0.x() / tStep) * tStep; t <= d1.x(); t += tStep) {
        const double x = toScreen(t, 0).x();
        p.setPen(QColor(0x34, 0x36, 0x3a));
        p.drawLine(QPointF(x, plot.top()), QPointF(x, plot.bottom()));
        p.setPen(QColor(0xa8, 0xac, 0xb2));
        p.drawText(QRectF(x - 30, 2, 60, kRulerHeight - 4), Qt::AlignCenter, QString::number(t));
    }
    // Value grid and labels.
    const double vStep = niceStep(sy_, 28.0);
    for (double v = std::ceil(d1.y() / vStep) * vStep; v <= d0.y(); v += vStep) {
        const double y = toScreen(0, v).y();
        p.setPen(std::abs(v) < vStep * 1e-6 ? QColor(0x50, 0x52, 0x58) : QColor(0x34, 0x36, 0x3a));
        p.drawLine(QPointF(plot.left(), y), QPointF(plot.right(), y));
        p.setPen(QColor(0xa8, 0xac, 0xb2));
        p.drawText(QRectF(0, y - 8, kLabelWidth - 4, 16), Qt::AlignRight | Qt::AlignVCenter, numberLabel(v, vStep));
    }
    p.setPen(QColor(0x40, 0x42, 0x48));
    p.drawLine(QPointF(plot.left(), plot.top()), QPointF(plot.right(), plot.top()));

    p.save();
    p.setClipRect(plot);
    // Curves.
    for (const CurveChannel& c : editor_.channels()) {
        if (!editor_.isVisible(c)) continue;
        const Curve* curve = editor_.curveOf(c);
        if (!curve) continue;
        const QColor color = curveColor(c.channel, doc.typeOf(c.owner));
        QPainterPath path;
        bool first = true;
        for (double x = plot.left(); x <= plot.right() + 2.0; x += 2.0) {
            const double t = toData(QPointF(x, 0)).x();
            const double v = curve->evaluate(t);
            if (!std::isfinite(v)) continue;
            const QPointF s(x, toScreen(t, v).y());
            if (first) path.moveTo(s);
            else path.lineTo(s);
            first = false;
        }
        p.setPen(QPen(color, 1.8));
        p.setBrush(Qt::NoBrush);
        p.drawPath(path);
        // Handles of the selected keys, then the keys.
        for (std::size_t i = 0; i < curve->size(); ++i) {
            const CurveKeyRef ref{c.owner, c.channel, i};
            if (!editor_.selectedKeys().count(ref)) continue;
            const QPointF k = editor_.keyPos(ref);
            for (int side = 0; side < 2; ++side) {
                const bool right = side == 1;
                if (right ? !editor_.hasRightHandle(*curve, i) : !editor_.hasLeftHandle(*curve, i)) continue;
                const QPointF h = editor_.handlePos(ref, right);
                p.setPen(QPen(QColor(0xd0, 0xd0, 0xd0), 1.0));
                p.drawLine(k, h);
                p.setBrush(curve->key(i).tangentMode == TangentMode::Broken ? QColor(0xff, 0x90, 0x60)
                                                                              : QColor(0xe8, 0xe8, 0xe8));
                p.drawEllipse(h, 4.0, 4.0);
            }
        }
        for (std::size_t i = 0; i < curve->size(); ++i) {
            const CurveKeyRef ref{c.owner, c.channel, i};
            const bool sel = editor_.selectedKeys().count(ref) > 0;
            const QPointF k = editor_.keyPos(ref);
            p.setPen(QPen(sel ? QColor(0xff, 0xff, 0xff) : QColor(0x10, 0x10, 0x10), 1.2));
            p.setBrush(sel ? QColor(0xff, 0xe0, 0x60) : color);
            const double r = sel ? 4.5 : 3.5;
            if (curve->key(i).interpolation == Interpolation::Constant) {
                p.drawRect(QRectF(k.x() - r, k.y() - r, 2 * r, 2 * r));
            } else {
                QPainterPath diamond;
                diamond.moveTo(k + QPointF(0, -r - 1));
                diamond.lineTo(k + QPointF(r + 1, 0));
                diamond.lineTo(k + QPointF(0, r + 1));
                diamond.lineTo(k + QPointF(-r - 1, 0));
                diamond.closeSubpath();
                p.drawPath(diamond);
            }
        }
    }
    p.restore();

    // The current frame.
    const double xc = currentFrameX();
    if (xc >= plot.left() - 1 && xc <= plot.right() + 1) {
        p.setPen(QPen(QColor(0xff, 0x55, 0x44), 1.5));
        p.drawLine(QPointF(xc, 0), QPointF(xc, height()));
        const QRectF box(xc - 18, 2, 36, kRulerHeight - 6);
        p.fillRect(box, QColor(0xff, 0x55, 0x44));
        p.setPen(Qt::white);
        p.drawText(box, Qt::AlignCenter, QString::number(std::round(editor_.session().currentFrame() * 100.0) / 100.0));
    }
    if (drag_ == Drag::Box) {
        p.setPen(QPen(QColor(0x9c, 0xc8, 0xff), 1.0, Qt::DashLine));
        p.setBrush(QColor(0x9c, 0xc8, 0xff, 40));
        p.drawRect(QRectF(pressScreen_, boxEnd_).normalized());
    }
    if (editor_.channels().empty()) {
        p.setPen(QColor(0x90, 0x94, 0x9a));
        p.drawText(plot.adjusted(8, 0, -8, 0), Qt::AlignCenter | Qt::TextWordWrap,   // wrapped in a narrow editor
                   tr("No animated channel here.\nKey a parameter (I in the timeline, or the inspector's key buttons)."));
    }
    if (hasFocus()) {
        p.setPen(QPen(QColor(0x60, 0x90, 0xd0), 1.0));
        p.setBrush(Qt::NoBrush);
        p.drawRect(rect().adjusted(0, 0, -1, -1));
    }
}

void CurveView::mousePressEvent(QMouseEvent* event) {
    setFocus(Qt::MouseFocusReason);
    const QPointF pos = event->position();
    pressScreen_ = lastScreen_ = pos;
    if (event->button() == Qt::MiddleButton ||
        (event->button() == Qt::LeftButton && (event->modifiers() & Qt::AltModifier))) {
        drag_ = Drag::Pan;
        return;
    }
    if (event->button() != Qt::LeftButton) return;
    if (pos.y() < kRulerHeight) {
        drag_ = Drag::Scrub;
        const double t = toData(pos).x();
        editor_.session().setCurrentFrame(editor_.snapToFrames() ? std::round(t) : t);
        return;
    }
    if (auto h = editor_.handleAt(pos)) {
        drag_ = Drag::Handle;
        editor_.beginHandleDrag(h->first, h->second);
        return;
    }
    if (auto key = editor_.keyAt(pos)) {
        std::set<CurveKeyRef> sel = editor_.selectedKeys();
        if (event->modifiers() & Qt::ControlModifier) {
            if (!sel.erase(*key)) sel.insert(*key);
        } else if (event->modifiers() & Qt::ShiftModifier) {
            sel.insert(*key);
        } else if (!sel.count(*key)) {
            sel = {*key};
        }
        editor_.setSelectedKeys(sel);
        if (sel.count(*key)) {
            drag_ = Drag::Keys;
            editor_.beginKeyDrag();
            // The pressed key is the one that snaps to whole frames.
            const Curve* c = editor_.curveOf({key->owner, key->channel});
            anchor_ = c ? QPointF(c->key(key->index).time, c->key(key->index).value) : toData(pos);
        }
        return;
    }
    drag_ = Drag::Box;
    additive_ = (event->modifiers() & (Qt::ShiftModifier | Qt::ControlModifier)) != 0;
    boxEnd_ = pos;
}

void CurveView::mouseMoveEvent(QMouseEvent* event) {
    const QPointF pos = event->position();
    switch (drag_) {
        case Drag::None: return;
        case Drag::Pan: {
            framed_.reset();
            const QPointF d = pos - lastScreen_;
            t0_ -= d.x() / sx_;
            v0_ += d.y() / sy_;
            update();
            break;
        }
        case Drag::Scrub: {
            const double t = toData(pos).x();
            editor_.session().setCurrentFrame(editor_.snapToFrames() ? std::round(t) : t);
            break;
        }
        case Drag::Keys: {
            double dt = (pos.x() - pressScreen_.x()) / sx_;
            double dv = -(pos.y() - pressScreen_.y()) / sy_;
            if (event->modifiers() & Qt::ShiftModifier) {
                // Keep to the axis the drag went furthest along.
                if (std::abs(pos.x() - pressScreen_.x()) >= std::abs(pos.y() - pressScreen_.y())) dv = 0.0;
                else dt = 0.0;
            }
            if (editor_.snapToFrames()) dt = std::round(anchor_.x() + dt) - anchor_.x();
            editor_.moveSelectedKeys(dt, dv, editor_.dragInteraction_);
            break;
        }
        case Drag::Handle: editor_.dragHandle(toData(pos)); break;
        case Drag::Box:
            boxEnd_ = pos;
            update();
            break;
    }
    lastScreen_ = pos;
}

void CurveView::mouseReleaseEvent(QMouseEvent* event) {
    if (drag_ == Drag::Keys || drag_ == Drag::Handle) mouseMoveEvent(event);
    if (drag_ == Drag::Box) {
        boxEnd_ = event->position();
        editor_.boxSelect(QRectF(pressScreen_, boxEnd_).normalized(), additive_);
    }
    drag_ = Drag::None;
    update();
}

void CurveView::wheelEvent(QWheelEvent* event) {
    const double steps = event->angleDelta().y() / 120.0;
    if (steps == 0.0) return;
    const double f = std::pow(1.2, steps);
    framed_.reset();
    const QPointF anchor = toData(event->position());
    const bool timeOnly = event->modifiers() & Qt::ShiftModifier;
    const bool valueOnly = event->modifiers() & Qt::ControlModifier;
    if (!valueOnly) sx_ = std::clamp(sx_ * f, 1e-3, 1e4);
    if (!timeOnly) sy_ = std::clamp(sy_ * f, 1e-6, 1e8);
    // Keep the point under the mouse.
    const QPointF after = toData(event->position());
    t0_ += anchor.x() - after.x();
    v0_ += anchor.y() - after.y();
    update();
    event->accept();
}

// --- editor ------------------------------------------------------------------------------

CurveEditor::CurveEditor(DocumentSession& session, QWidget* parent)
    : QWidget(parent), session_(session), view_(new CurveView(*this, this)), legend_(new QListWidget(this)) {
    setObjectName(QStringLiteral("curveEditor"));
    // The tool row wraps onto more rows when the panel is narrower than its buttons
    // (docs/studio.md, "Panels"), instead of making the panel that wide: a dock's
    // minimum width that does not fit beside the others makes QMainWindow draw it over its
    // neighbour (the Inspector, at 1280 x 800).
    auto* bar = new ToolStrip(this);
    bar->setObjectName(QStringLiteral("curveToolRow"));
    bar->layout()->setContentsMargins(4, 2, 4, 2);
    auto button = [&](const QString& text, const QString& tip, const QString& name, auto slot) {
        auto* b = new QToolButton;
        b->setText(text);
        b->setToolTip(tip);
        b->setObjectName(name);
        b->setAutoRaise(true);
        connect(b, &QToolButton::clicked, this, slot);
        bar->addWidget(b);
        return b;
    };
    button(tr("Constant"), tr("Selected keys: hold the value until the next key"), QStringLiteral("curveConstant"),
           [this] { setInterpolation(Interpolation::Constant); });
    button(tr("Linear"), tr("Selected keys: straight line to the next key"), QStringLiteral("curveLinear"),
           [this] { setInterpolation(Interpolation::Linear); });
    button(tr("Bezier"), tr("Selected keys: smooth curve with tangent handles"), QStringLiteral("curveBezier"),
           [this] { setInterpolation(Interpolation::Bezier); });
    bar->addSeparator();
    button(tr("Auto"), tr("Tangents computed from the neighbours, never overshooting"), QStringLiteral("curveAuto"),
           [this] { setTangentMode(TangentMode::Auto); });
    button(tr("Free"), tr("Your tangents, kept aligned"), QStringLiteral("curveFree"),
           [this] { setTangentMode(TangentMode::Free); });
    button(tr("Broken"), tr("Two independent tangents"), QStringLiteral("curveBroken"),
           [this] { setTangentMode(TangentMode::Broken); });
    bar->addSeparator();
    button(tr("Frame all"), tr("Show every visible curve (A)"), QStringLiteral("curveFrameAll"), [this] { frameAll(); });
    button(tr("Frame selected"), tr("Show the selected keys (F)"), QStringLiteral("curveFrameSelected"),
           [this] { frameSelected(); });
    snapBox_ = new QCheckBox(tr("Snap"));
    snapBox_->setToolTip(tr("Keys move in whole frames"));
    snapBox_->setChecked(snap_);
    connect(snapBox_, &QCheckBox::toggled, this, &CurveEditor::setSnapToFrames);
    bar->addWidget(snapBox_);

    // Left column: the legend, then the selected key's time and value.
    auto* side = new QWidget(this);
    auto* sideLayout = new QGridLayout(side);
    sideLayout->setContentsMargins(2, 2, 2, 2);
    sideLayout->setSpacing(2);
    timeField_ = new QDoubleSpinBox(side);
    timeField_->setObjectName(QStringLiteral("curveKeyTime"));
    timeField_->setRange(-1e6, 1e6);
    timeField_->setDecimals(3);
    timeField_->setKeyboardTracking(false);
    timeField_->setToolTip(tr("Time of the selected key, in frames"));
    valueField_ = new QDoubleSpinBox(side);
    valueField_->setObjectName(QStringLiteral("curveKeyValue"));
    valueField_->setRange(-1e6, 1e6);
    valueField_->setDecimals(4);
    valueField_->setSingleStep(0.01);
    valueField_->setKeyboardTracking(false);
    valueField_->setToolTip(tr("Value of the selected keys"));
    statusLabel_ = new QLabel(side);
    statusLabel_->setObjectName(QStringLiteral("curveStatus"));
    statusLabel_->setWordWrap(true);
    legend_->setObjectName(QStringLiteral("curveLegend"));
    legend_->setToolTip(tr("Tick a channel to show its curve"));
    legend_->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    legend_->setTextElideMode(Qt::ElideMiddle);
    sideLayout->addWidget(legend_, 0, 0, 1, 2);
    sideLayout->addWidget(new QLabel(tr("Time"), side), 1, 0);
    sideLayout->addWidget(timeField_, 1, 1);
    sideLayout->addWidget(new QLabel(tr("Value"), side), 2, 0);
    sideLayout->addWidget(valueField_, 2, 1);
    sideLayout->addWidget(statusLabel_, 3, 0, 1, 2);
    sideLayout->setRowStretch(0, 1);

    auto* splitter = new QSplitter(Qt::Horizontal, this);
    splitter->addWidget(side);
    splitter->addWidget(view_);
    splitter->setStretchFactor(0, 0);
    splitter->setStretchFactor(1, 1);
    splitter->setSizes({170, 10000});
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(0);
    layout->addWidget(bar);
    layout->addWidget(splitter, 1);

    connect(legend_, &QListWidget::itemChanged, this, [this](QListWidgetItem* item) {
        if (updating_) return;
        const auto i = static_cast<std::size_t>(item->data(Qt::UserRole).toInt());
        if (i < channels_.size()) setChannelVisible(channels_[i], item->checkState() == Qt::Checked);
    });
    connect(timeField_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
        if (!updating_) setSelectedTime(v);
    });
    connect(valueField_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
        if (!updating_) setSelectedValue(v);
    });
    // It shows curves only: an edit of static values (a point dragged, a slider) redraws nothing.
    connect(&session_, &DocumentSession::documentEdited, this, [this](const DocumentChange& change) {
        if (change.changesCurves()) rebuildChannels();
    });
    connect(&session_, &DocumentSession::historyMoved, this, [this] { setStatus(QString()); });
    connect(&session_, &DocumentSession::currentNodeChanged, this, [this] {
        selected_.clear();
        rebuildChannels();
    });
    connect(&session_, &DocumentSession::currentFrameChanged, view_, qOverload<>(&QWidget::update));
    rebuildChannels();
}

void CurveEditor::setStatus(const QString& message) {
    status_ = message;
    statusLabel_->setText(message);
}

const Curve* CurveEditor::curveOf(const CurveChannel& c) const {
    const Document& doc = session_.document();
    if (!c.owner.empty() && !doc.findNode(c.owner)) return nullptr;
    const auto& curves = doc.curves(c.owner);
    auto it = curves.find(c.channel);
    return it == curves.end() ? nullptr : &it->second;
}

void CurveEditor::rebuildChannels() {
    const Document& doc = session_.document();
    std::string owner = session_.currentNode().toStdString();
    if (!owner.empty() && !doc.findNode(owner)) owner.clear();
    std::vector<CurveChannel> list;
    if (!owner.empty())
        for (const auto& [channel, curve] : doc.curves(owner)) list.push_back({owner, channel});
    for (const auto& [channel, curve] : doc.curves(kSceneOwner)) list.push_back({std::string(), channel});
    owner_ = owner;
    channels_ = std::move(list);

    updating_ = true;
    legend_->clear();
    for (std::size_t i = 0; i < channels_.size(); ++i) {
        const CurveChannel& c = channels_[i];
        QPixmap swatch(12, 12);
        swatch.fill(curveColor(c.channel, session_.document().typeOf(c.owner)));
        auto* item = new QListWidgetItem(QIcon(swatch), c.owner.empty() ? tr("scene: %1").arg(qs(c.channel)) : qs(c.channel),
                                         legend_);
        item->setFlags(Qt::ItemIsEnabled | Qt::ItemIsUserCheckable | Qt::ItemIsSelectable);
        item->setCheckState(isVisible(c) ? Qt::Checked : Qt::Unchecked);
        item->setData(Qt::UserRole, static_cast<int>(i));
        item->setToolTip(c.owner.empty() ? tr("scene channel %1").arg(qs(c.channel))
                                         : tr("%1 of node '%2'").arg(qs(c.channel), qs(c.owner)));
    }
    updating_ = false;

    // Keep only the selected keys that still exist.
    std::erase_if(selected_, [&](const CurveKeyRef& k) {
        const Curve* c = curveOf({k.owner, k.channel});
        return !c || k.index >= c->size();
    });
    // Reframed for another node, and when the shot's range is set to something else.
    if (framedFor_ != owner || framedRange_ != doc.explicitFrameRange()) {
        framedFor_ = owner;
        framedRange_ = doc.explicitFrameRange();
        frameAll();
    }
    refreshFields();
    view_->update();
}

bool CurveEditor::isVisible(const CurveChannel& c) const {
    if (auto it = visibility_.find(c); it != visibility_.end()) return it->second;
    return !c.owner.empty() || owner_.empty();
}

void CurveEditor::setChannelVisible(const CurveChannel& c, bool visible) {
    visibility_[c] = visible;
    if (!visible) std::erase_if(selected_, [&](const CurveKeyRef& k) { return k.owner == c.owner && k.channel == c.channel; });
    updating_ = true;
    for (int i = 0; i < legend_->count(); ++i) {
        QListWidgetItem* item = legend_->item(i);
        const auto idx = static_cast<std::size_t>(item->data(Qt::UserRole).toInt());
        if (idx < channels_.size() && channels_[idx] == c) item->setCheckState(visible ? Qt::Checked : Qt::Unchecked);
    }
    updating_ = false;
    refreshFields();
    view_->update();
}

void CurveEditor::setSelectedKeys(std::set<CurveKeyRef> keys) {
    selected_ = std::move(keys);
    refreshFields();
    view_->update();
}

void CurveEditor::refreshFields() {
    updating_ = true;
    const CurveKeyRef* first = selected_.empty() ? nullptr : &*selected_.begin();
    const Curve* c = first ? curveOf({first->owner, first->channel}) : nullptr;
    const bool one = selected_.size() == 1 && c;
    timeField_->setEnabled(one);
    valueField_->setEnabled(c != nullptr);
    if (c && first->index < c->size()) {
        timeField_->setValue(c->key(first->index).time);
        valueField_->setValue(c->key(first->index).value);
    }
    updating_ = false;
}

QPointF CurveEditor::keyPos(const CurveKeyRef& key) const {
    const Curve* c = curveOf({key.owner, key.channel});
    if (!c || key.index >= c->size()) return {};
    const Key& k = c->key(key.index);
    return view_->toScreen(k.time, k.value);
}

QPointF CurveEditor::handlePos(const CurveKeyRef& key, bool right) const {
    const Curve* c = curveOf({key.owner, key.channel});
    if (!c || key.index >= c->size()) return {};
    const Key& k = c->key(key.index);
    const Handle& h = right ? k.right : k.left;
    return view_->toScreen(k.time + h.dt, k.value + h.dv);
}

bool CurveEditor::hasLeftHandle(const Curve& c, std::size_t i) const {
    return i > 0 && i < c.size() && c.key(i - 1).interpolation == Interpolation::Bezier;
}

bool CurveEditor::hasRightHandle(const Curve& c, std::size_t i) const {
    return i + 1 < c.size() && c.key(i).interpolation == Interpolation::Bezier;
}

std::optional<CurveKeyRef> CurveEditor::keyAt(const QPointF& screen) const {
    std::optional<CurveKeyRef> best;
    double bestDist = kKeyHit;
    for (const CurveChannel& ch : channels_) {
        if (!isVisible(ch)) continue;
        const Curve* c = curveOf(ch);
        if (!c) continue;
        for (std::size_t i = 0; i < c->size(); ++i) {
            const CurveKeyRef ref{ch.owner, ch.channel, i};
            const QPointF d = keyPos(ref) - screen;
            const double dist = std::hypot(d.x(), d.y());
            // On a tie the selected key wins, else the first listed.
            if (dist < bestDist || (dist == bestDist && selected_.count(ref) && !(best && selected_.count(*best)))) {
                bestDist = dist;
                best = ref;
            }
        }
    }
    return best;
}

std::optional<std::pair<CurveKeyRef, bool>> CurveEditor::handleAt(const QPointF& screen) const {
    std::optional<std::pair<CurveKeyRef, bool>> best;
    double bestDist = kKeyHit - 1.0;
    for (const CurveKeyRef& ref : selected_) {
        const Curve* c = curveOf({ref.owner, ref.channel});
        if (!c) continue;
        for (int side = 0; side < 2; ++side) {
            const bool right = side == 1;
            if (right ? !hasRightHandle(*c, ref.index) : !hasLeftHandle(*c, ref.index)) continue;
            const QPointF d = handlePos(ref, right) - screen;
            const double dist = std::hypot(d.x(), d.y());
            if (dist <= bestDist) {
                bestDist = dist;
                best = std::make_pair(ref, right);
            }
        }
    }
    return best;
}

void CurveEditor::boxSelect(const QRectF& screenRect, bool additive) {
    std::set<CurveKeyRef> sel = additive ? selected_ : std::set<CurveKeyRef>{};
    for (const CurveChannel& ch : channels_) {
        if (!isVisible(ch)) continue;
        const Curve* c = curveOf(ch);
        if (!c) continue;
        for (std::size_t i = 0; i < c->size(); ++i) {
            const CurveKeyRef ref{ch.owner, ch.channel, i};
            if (screenRect.contains(keyPos(ref))) sel.insert(ref);
        }
    }
    setSelectedKeys(std::move(sel));
}

bool CurveEditor::editCurves(const QString& text, const std::map<CurveChannel, Curve>& curves, std::uint64_t interaction) {
    try {
        session_.edit(text, [&](Document& d) {
            for (const auto& [c, curve] : curves) d.setCurve(c.owner, c.channel, curve);
        }, interaction);
    } catch (const InputError& e) {
        setStatus(qs(e.diagnostics().empty() ? e.what() : e.diagnostics().front().message));
        return false;
    }
    setStatus({});
    return true;
}

bool CurveEditor::setInterpolation(Interpolation interpolation) {
    std::map<CurveChannel, Curve> curves;
    for (const CurveKeyRef& k : selected_) {
        const CurveChannel ch{k.owner, k.channel};
        if (!curves.count(ch)) {
            const Curve* c = curveOf(ch);
            if (!c) continue;
            curves[ch] = *c;
        }
        curves[ch].setInterpolation(k.index, interpolation);
    }
    if (curves.empty()) {
        setStatus(tr("Select keys first"));
        return false;
    }
    return editCurves(tr("Set interpolation"), curves);
}

bool CurveEditor::setTangentMode(TangentMode mode) {
    std::map<CurveChannel, Curve> curves;
    for (const CurveKeyRef& k : selected_) {
        const CurveChannel ch{k.owner, k.channel};
        if (!curves.count(ch)) {
            const Curve* c = curveOf(ch);
            if (!c) continue;
            curves[ch] = *c;
        }
        curves[ch].setTangentMode(k.index, mode);
    }
    if (curves.empty()) {
        setStatus(tr("Select keys first"));
        return false;
    }
    return editCurves(tr("Set tangent mode"), curves);
}

bool CurveEditor::deleteSelectedKeys() {
    std::map<CurveChannel, Curve> curves;
    // Highest index first within each curve, so the others keep theirs.
    for (auto it = selected_.rbegin(); it != selected_.rend(); ++it) {
        const CurveChannel ch{it->owner, it->channel};
        if (!curves.count(ch)) {
            const Curve* c = curveOf(ch);
            if (!c) continue;
            curves[ch] = *c;
        }
        if (it->index < curves[ch].size()) curves[ch].removeKey(it->index);
    }
    if (curves.empty()) return false;
    selected_.clear();
    return editCurves(tr("Delete keys"), curves);
}

bool CurveEditor::setSelectedTime(double time) {
    if (selected_.size() != 1) return false;
    const CurveKeyRef k = *selected_.begin();
    const Curve* c = curveOf({k.owner, k.channel});
    if (!c || k.index >= c->size()) return false;
    if (c->key(k.index).time == time) return true;
    Curve copy = *c;
    std::size_t index = 0;
    try {
        index = copy.setKeyTime(k.index, time);
    } catch (const std::invalid_argument&) {
        setStatus(tr("There already is a key at frame %1").arg(time));
        refreshFields();
        return false;
    }
    if (!editCurves(tr("Set key time"), {{CurveChannel{k.owner, k.channel}, copy}})) {
        refreshFields();
        return false;
    }
    setSelectedKeys({CurveKeyRef{k.owner, k.channel, index}});
    return true;
}

bool CurveEditor::setSelectedValue(double value) {
    std::map<CurveChannel, Curve> curves;
    for (const CurveKeyRef& k : selected_) {
        const CurveChannel ch{k.owner, k.channel};
        if (!curves.count(ch)) {
            const Curve* c = curveOf(ch);
            if (!c) continue;
            curves[ch] = *c;
        }
        if (k.index < curves[ch].size()) curves[ch].setKeyValue(k.index, value);
    }
    if (curves.empty()) return false;
    if (!editCurves(tr("Set key value"), curves)) {
        refreshFields();
        return false;
    }
    return true;
}

void CurveEditor::beginKeyDrag() {
    dragCurves_.clear();
    for (const CurveKeyRef& k : selected_) {
        const CurveChannel ch{k.owner, k.channel};
        if (const Curve* c = curveOf(ch)) dragCurves_[ch] = *c;
    }
    dragKeys_ = selected_;
    dragInteraction_ = session_.newInteraction();
}

bool CurveEditor::moveSelectedKeys(double dt, double dv, std::uint64_t interaction) {
    const bool dragging = interaction != 0 && interaction == dragInteraction_;
    std::map<CurveChannel, Curve> sources;
    const std::set<CurveKeyRef>& keys = dragging ? dragKeys_ : selected_;
    if (dragging) {
        sources = dragCurves_;
    } else {
        for (const CurveKeyRef& k : keys)
            if (const Curve* c = curveOf({k.owner, k.channel})) sources[{k.owner, k.channel}] = *c;
    }
    std::map<CurveChannel, Curve> moved;
    std::set<CurveKeyRef> newSelection;
    for (const auto& [ch, curve] : sources) {
        struct Tagged {
            Key key;
            bool selected;
        };
        std::vector<Tagged> list;
        for (std::size_t i = 0; i < curve.size(); ++i) {
            Key k = curve.key(i);
            const bool sel = keys.count(CurveKeyRef{ch.owner, ch.channel, i}) > 0;
            if (sel) {
                k.time += dt;
                k.value += dv;
            }
            list.push_back({k, sel});
        }
        std::stable_sort(list.begin(), list.end(), [](const Tagged& a, const Tagged& b) { return a.key.time < b.key.time; });
        std::vector<Key> sorted;
        for (std::size_t i = 0; i < list.size(); ++i) {
            if (i > 0 && list[i].key.time == list[i - 1].key.time) {
                setStatus(tr("There already is a key at frame %1").arg(list[i].key.time));
                return false;
            }
            sorted.push_back(list[i].key);
            if (list[i].selected) newSelection.insert({ch.owner, ch.channel, i});
        }
        try {
            moved[ch] = Curve::fromKeys(sorted, curve.extrapolationBefore(), curve.extrapolationAfter(), curve.defaultValue());
        } catch (const std::invalid_argument& e) {
            setStatus(QString::fromUtf8(e.what()));
            return false;
        }
    }
    if (moved.empty()) return false;
    if (!editCurves(tr("Move keys"), moved, interaction)) return false;
    setSelectedKeys(std::move(newSelection));
    return true;
}

void CurveEditor::beginHandleDrag(const CurveKeyRef& key, bool right) {
    dragCurves_.clear();
    if (const Curve* c = curveOf({key.owner, key.channel})) dragCurves_[{key.owner, key.channel}] = *c;
    dragHandle_ = std::make_pair(key, right);
    dragInteraction_ = session_.newInteraction();
}

void CurveEditor::dragHandle(const QPointF& dataPos) {
    if (!dragHandle_) return;
    const auto& [key, right] = *dragHandle_;
    auto it = dragCurves_.find({key.owner, key.channel});
    if (it == dragCurves_.end() || key.index >= it->second.size()) return;
    Curve c = it->second;
    const Key& k = c.key(key.index);
    Handle h{dataPos.x() - k.time, dataPos.y() - k.value};
    if (right) {
        h.dt = std::max(0.0, h.dt);
        c.setRightHandle(key.index, h);
    } else {
        h.dt = std::min(0.0, h.dt);
        c.setLeftHandle(key.index, h);
    }
    editCurves(tr("Edit tangent"), {{CurveChannel{key.owner, key.channel}, c}}, dragInteraction_);
}

void CurveEditor::frameAll() {
    double t0 = std::numeric_limits<double>::infinity(), t1 = -t0, v0 = t0, v1 = -t0;
    for (const CurveChannel& ch : channels_) {
        if (!isVisible(ch)) continue;
        const Curve* c = curveOf(ch);
        if (!c) continue;
        for (const Key& k : c->keys()) {
            t0 = std::min(t0, k.time);
            t1 = std::max(t1, k.time);
            v0 = std::min(v0, k.value);
            v1 = std::max(v1, k.value);
        }
        // The drawn curve between the keys (Bezier segments may bulge).
        if (c->size() > 1) {
            for (int i = 0; i <= 64; ++i) {
                const double v = c->evaluate(c->keys().front().time + (c->keys().back().time - c->keys().front().time) * i / 64.0);
                v0 = std::min(v0, v);
                v1 = std::max(v1, v);
            }
        }
    }
    if (!std::isfinite(t0)) {
        const FrameRange r = session_.document().frameRange();
        t0 = r.start;
        t1 = r.end;
        v0 = 0.0;
        v1 = 1.0;
    } else if (const auto& r = session_.document().explicitFrameRange()) {
        // The shot's range is shown whole, with the keys (some may lie outside it).
        t0 = std::min(t0, static_cast<double>(r->start));
        t1 = std::max(t1, static_cast<double>(r->end));
    }
    view_->frameRect(t0, t1, v0, v1);
}

void CurveEditor::frameSelected() {
    if (selected_.empty()) {
        frameAll();
        return;
    }
    double t0 = std::numeric_limits<double>::infinity(), t1 = -t0, v0 = t0, v1 = -t0;
    for (const CurveKeyRef& k : selected_) {
        const Curve* c = curveOf({k.owner, k.channel});
        if (!c || k.index >= c->size()) continue;
        const Key& key = c->key(k.index);
        t0 = std::min(t0, key.time);
        t1 = std::max(t1, key.time);
        v0 = std::min(v0, key.value);
        v1 = std::max(v1, key.value);
    }
    if (std::isfinite(t0)) view_->frameRect(t0, t1, v0, v1);
}

void CurveEditor::setSnapToFrames(bool on) {
    snap_ = on;
    if (snapBox_->isChecked() != on) snapBox_->setChecked(on);
}

}  // namespace glint::ui
