#include "glint/ui/animation/timeline.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QSpinBox>
#include <QPixmap>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>

#include "glint/ui/document/document_session.hpp"

namespace glint::ui {

namespace {

constexpr int kRulerHeight = 46;
constexpr double kMarkerHit = 7.0;

QString qs(const std::string& s) { return QString::fromStdString(s); }

// A "nice" step between frame labels so that they are at least `minPx` apart.
double tickStep(double pxPerFrame, double minPx) {
    static const double steps[] = {1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000};
    for (double s : steps)
        if (s * pxPerFrame >= minPx) return s;
    return 10000.0;
}

enum class Glyph { Start, Back, Play, Pause, Forward, End };

// Transport icons drawn in the widget's text colour (so they read on light and dark themes).
QIcon transportIcon(Glyph g, const QColor& color) {
    QPixmap pm(32, 32);
    pm.fill(Qt::transparent);
    QPainter p(&pm);
    p.setRenderHint(QPainter::Antialiasing);
    p.setPen(Qt::NoPen);
    p.setBrush(color);
    auto triangle = [&](double x0, double x1) {   // pointing from x0 to x1
        QPainterPath t;
        t.moveTo(x0, 7);
        t.lineTo(x1, 16);
        t.lineTo(x0, 25);
        t.closeSubpath();
        p.drawPath(t);
    };
    switch (g) {
        case Glyph::Start: p.drawRect(QRectF(7, 7, 3, 18)); triangle(25, 11); break;
        case Glyph::Back: triangle(23, 9); break;
        case Glyph::Play: triangle(9, 25); break;
        case Glyph::Pause: p.drawRect(QRectF(9, 7, 5, 18)); p.drawRect(QRectF(18, 7, 5, 18)); break;
        case Glyph::Forward: triangle(9, 23); break;
        case Glyph::End: triangle(7, 21); p.drawRect(QRectF(22, 7, 3, 18)); break;
    }
    return QIcon(pm);
}

}  // namespace

// --- ruler -------------------------------------------------------------------------------

TimelineRuler::TimelineRuler(Timeline& timeline, QWidget* parent) : QWidget(parent), timeline_(timeline) {
    setObjectName(QStringLiteral("timelineRuler"));
    setFocusPolicy(Qt::StrongFocus);
    setMouseTracking(true);
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
}

QSize TimelineRuler::sizeHint() const { return {600, kRulerHeight}; }
QSize TimelineRuler::minimumSizeHint() const { return {200, kRulerHeight}; }

void TimelineRuler::shownRange(double& first, double& last) const {
    const FrameRange r = timeline_.session().document().frameRange();
    first = r.start - 1.0;
    last = r.end + 1.0;
    const double current = timeline_.session().currentFrame();
    first = std::min(first, std::floor(current) - 1.0);
    last = std::max(last, std::ceil(current) + 1.0);
}

double TimelineRuler::xOfFrame(double frame) const {
    double first = 0.0, last = 0.0;
    shownRange(first, last);
    const double margin = 12.0;
    return margin + (frame - first) / (last - first) * (width() - 2.0 * margin);
}

double TimelineRuler::frameOfX(double x) const {
    double first = 0.0, last = 0.0;
    shownRange(first, last);
    const double margin = 12.0;
    return first + (x - margin) / std::max(1.0, width() - 2.0 * margin) * (last - first);
}

QPoint TimelineRuler::keyMarkerPos(double frame) const {
    return {static_cast<int>(std::lround(xOfFrame(frame))), height() - 12};
}

void TimelineRuler::paintEvent(QPaintEvent* /*event*/) {
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    const Document& doc = timeline_.session().document();
    const FrameRange range = doc.frameRange();
    p.fillRect(rect(), QColor(0x23, 0x24, 0x27));
    // The shot's range.
    const double x0 = xOfFrame(range.start), x1 = xOfFrame(range.end);
    p.fillRect(QRectF(x0, 0.0, x1 - x0, height()), QColor(0x30, 0x33, 0x38));

    // Ticks and labels.
    double first = 0.0, last = 0.0;
    shownRange(first, last);
    const double pxPerFrame = (width() - 24.0) / (last - first);
    const double step = tickStep(pxPerFrame, 42.0);
    const double minor = tickStep(pxPerFrame, 6.0);
    QFont f = font();
    f.setPointSizeF(8.0);
    p.setFont(f);
    for (double fr = std::ceil(first / minor) * minor; fr <= last; fr += minor) {
        const double x = xOfFrame(fr);
        const bool major = std::fmod(std::abs(fr), step) < 1e-9;
        p.setPen(QColor(0x70, 0x74, 0x7a));
        p.drawLine(QPointF(x, 0.0), QPointF(x, major ? 10.0 : 5.0));
        if (major) {
            p.setPen(QColor(0xb0, 0xb4, 0xba));
            p.drawText(QRectF(x - 30.0, 10.0, 60.0, 14.0), Qt::AlignCenter, QString::number(fr));
        }
    }

    // Key markers.
    const auto& selected = timeline_.selectedKeyTimes();
    for (double t : timeline_.keyTimes()) {
        const QPointF c = keyMarkerPos(t);
        QPainterPath diamond;
        diamond.moveTo(c + QPointF(0, -6));
        diamond.lineTo(c + QPointF(6, 0));
        diamond.lineTo(c + QPointF(0, 6));
        diamond.lineTo(c + QPointF(-6, 0));
        diamond.closeSubpath();
        const bool sel = selected.count(t) > 0;
        p.setPen(QPen(QColor(0x10, 0x10, 0x10), 1.0));
        p.setBrush(sel ? QColor(0xff, 0xe0, 0x60) : QColor(0xe8, 0xa0, 0x40));
        p.drawPath(diamond);
    }

    // The current frame.
    const double current = timeline_.session().currentFrame();
    const double xc = xOfFrame(current);
    p.setPen(QPen(QColor(0xff, 0x55, 0x44), 2.0));
    p.drawLine(QPointF(xc, 0.0), QPointF(xc, height()));
    const QString label = QString::number(std::round(current * 100.0) / 100.0);
    const QRectF box(xc - 18.0, 0.0, 36.0, 13.0);
    p.fillRect(box, QColor(0xff, 0x55, 0x44));
    p.setPen(Qt::white);
    p.drawText(box, Qt::AlignCenter, label);
    if (hasFocus()) {
        p.setPen(QPen(QColor(0x60, 0x90, 0xd0), 1.0));
        p.setBrush(Qt::NoBrush);
        p.drawRect(rect().adjusted(0, 0, -1, -1));
    }
}

void TimelineRuler::mousePressEvent(QMouseEvent* event) {
    setFocus(Qt::MouseFocusReason);
    if (event->button() != Qt::LeftButton) return;
    const QPointF pos = event->position();
    // A key marker?
    double hit = 0.0;
    double best = kMarkerHit;
    bool found = false;
    for (double t : timeline_.keyTimes()) {
        const QPointF c = keyMarkerPos(t);
        const double d = std::abs(c.x() - pos.x());
        if (d <= best && std::abs(c.y() - pos.y()) <= 9.0) {
            best = d;
            hit = t;
            found = true;
        }
    }
    if (found) {
        std::set<double> sel = timeline_.selectedKeyTimes();
        if (event->modifiers() & Qt::ShiftModifier) {
            if (!sel.erase(hit)) sel.insert(hit);
        } else if (!sel.count(hit)) {
            sel = {hit};
        }
        timeline_.setSelectedKeyTimes(sel);
        if (sel.count(hit)) {
            drag_ = Drag::Keys;
            dragFrom_ = hit;
            timeline_.beginKeyDrag();
        }
        return;
    }
    if (!(event->modifiers() & Qt::ShiftModifier)) timeline_.setSelectedKeyTimes({});
    drag_ = Drag::Scrub;
    timeline_.scrubTo(frameOfX(pos.x()));
}

void TimelineRuler::mouseMoveEvent(QMouseEvent* event) {
    if (!(event->buttons() & Qt::LeftButton)) return;
    if (drag_ == Drag::Scrub) {
        timeline_.scrubTo(frameOfX(event->position().x()));
    } else if (drag_ == Drag::Keys) {
        timeline_.dragKeys(std::round(frameOfX(event->position().x()) - dragFrom_));
    }
}

void TimelineRuler::mouseReleaseEvent(QMouseEvent* event) {
    if (event->button() == Qt::LeftButton) {
        if (drag_ == Drag::Keys) timeline_.dragKeys(std::round(frameOfX(event->position().x()) - dragFrom_));
        drag_ = Drag::None;
    }
}

bool TimelineRuler::event(QEvent* event) {
    if (event->type() == QEvent::ShortcutOverride) {
        auto* k = static_cast<QKeyEvent*>(event);
        switch (k->key()) {
            case Qt::Key_Delete:
            case Qt::Key_Backspace:
            case Qt::Key_Left:
            case Qt::Key_Right:
            case Qt::Key_Home:
            case Qt::Key_End: event->accept(); return true;
            default: break;
        }
    }
    return QWidget::event(event);
}

void TimelineRuler::keyPressEvent(QKeyEvent* event) {
    switch (event->key()) {
        case Qt::Key_Delete:
        case Qt::Key_Backspace: timeline_.deleteKeys(); return;
        case Qt::Key_Left: timeline_.stepBackward(); return;
        case Qt::Key_Right: timeline_.stepForward(); return;
        case Qt::Key_Home: timeline_.jumpToStart(); return;
        case Qt::Key_End: timeline_.jumpToEnd(); return;
        case Qt::Key_I: timeline_.setKey(); return;
        case Qt::Key_Space: timeline_.togglePlay(); return;
        default: QWidget::keyPressEvent(event);
    }
}

// --- timeline ----------------------------------------------------------------------------

Timeline::Timeline(DocumentSession& session, QWidget* parent)
    : QWidget(parent), session_(session), ruler_(new TimelineRuler(*this, this)), timer_(new QTimer(this)) {
    setObjectName(QStringLiteral("timeline"));
    auto* bar = new QHBoxLayout;
    bar->setContentsMargins(4, 2, 4, 2);
    bar->setSpacing(2);
    const QColor ink = palette().color(QPalette::ButtonText);
    auto button = [&](std::optional<Glyph> icon, const QString& text, const QString& tip, const QKeySequence& key,
                      auto slot) {
        auto* b = new QToolButton(this);
        b->setText(text);
        if (icon) {
            b->setIcon(transportIcon(*icon, ink));
            b->setToolButtonStyle(Qt::ToolButtonIconOnly);
        }
        b->setToolTip(key.isEmpty() ? tip : QStringLiteral("%1 (%2)").arg(tip, key.toString(QKeySequence::NativeText)));
        b->setAutoRaise(true);
        connect(b, &QToolButton::clicked, this, slot);
        bar->addWidget(b);
        if (!key.isEmpty()) {
            auto* a = new QAction(b);
            a->setShortcut(key);
            a->setShortcutContext(Qt::WindowShortcut);
            connect(a, &QAction::triggered, this, slot);
            addAction(a);
        }
        return b;
    };
    button(Glyph::Start, tr("Start"), tr("Jump to start"), QKeySequence(Qt::SHIFT | Qt::Key_Left), [this] { jumpToStart(); });
    button(Glyph::Back, tr("Back"), tr("Step back one frame"), QKeySequence(Qt::Key_Comma), [this] { stepBackward(); });
    playButton_ = button(Glyph::Play, tr("Play"), tr("Play / pause"), QKeySequence(Qt::Key_Space), [this] { togglePlay(); });
    playButton_->setObjectName(QStringLiteral("timelinePlay"));
    button(Glyph::Forward, tr("Forward"), tr("Step forward one frame"), QKeySequence(Qt::Key_Period), [this] { stepForward(); });
    button(Glyph::End, tr("End"), tr("Jump to end"), QKeySequence(Qt::SHIFT | Qt::Key_Right), [this] { jumpToEnd(); });
    loopButton_ = button(std::nullopt, tr("Loop"), tr("Loop playback"), QKeySequence(), [this] { setLoop(loopButton_->isChecked()); });
    loopButton_->setCheckable(true);
    loopButton_->setChecked(loop_);

    bar->addSpacing(8);
    bar->addWidget(new QLabel(tr("Frame"), this));
    frameSpin_ = new QDoubleSpinBox(this);
    frameSpin_->setObjectName(QStringLiteral("timelineFrame"));
    frameSpin_->setRange(-1e6, 1e6);
    frameSpin_->setDecimals(0);
    frameSpin_->setKeyboardTracking(false);
    bar->addWidget(frameSpin_);
    bar->addSpacing(8);
    bar->addWidget(new QLabel(tr("Range"), this));
    startSpin_ = new QSpinBox(this);
    startSpin_->setObjectName(QStringLiteral("timelineStart"));
    startSpin_->setRange(-1000000, 1000000);
    startSpin_->setKeyboardTracking(false);
    endSpin_ = new QSpinBox(this);
    endSpin_->setObjectName(QStringLiteral("timelineEnd"));
    endSpin_->setRange(-1000000, 1000000);
    endSpin_->setKeyboardTracking(false);
    bar->addWidget(startSpin_);
    bar->addWidget(new QLabel(QStringLiteral("\u2013"), this));
    bar->addWidget(endSpin_);
    bar->addSpacing(8);
    bar->addWidget(new QLabel(tr("fps"), this));
    fpsSpin_ = new QDoubleSpinBox(this);
    fpsSpin_->setObjectName(QStringLiteral("timelineFps"));
    fpsSpin_->setRange(0.01, 1000.0);
    fpsSpin_->setDecimals(3);
    fpsSpin_->setKeyboardTracking(false);
    bar->addWidget(fpsSpin_);
    bar->addSpacing(8);
    button(std::nullopt, tr("Key"), tr("Set keys at the current frame"), QKeySequence(Qt::Key_I), [this] { setKey(); });
    button(std::nullopt, tr("Delete key"), tr("Delete the selected keys (or those at the current frame); Delete in the ruler"),
           QKeySequence(), [this] { deleteKeys(); });
    statusLabel_ = new QLabel(this);
    statusLabel_->setObjectName(QStringLiteral("timelineStatus"));
    statusLabel_->setMinimumWidth(80);
    bar->addWidget(statusLabel_, 1);

    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(0);
    layout->addLayout(bar);
    layout->addWidget(ruler_);

    connect(frameSpin_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
        if (!updating_) scrubTo(v);
    });
    connect(fpsSpin_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
        if (!updating_) setFps(v);
    });
    connect(startSpin_, &QSpinBox::valueChanged, this, [this](int v) {
        if (!updating_) setFrameRange(v, std::max(v, endSpin_->value()));
    });
    connect(endSpin_, &QSpinBox::valueChanged, this, [this](int v) {
        if (!updating_) setFrameRange(std::min(v, startSpin_->value()), v);
    });

    timer_->setTimerType(Qt::PreciseTimer);
    timer_->setInterval(10);
    connect(timer_, &QTimer::timeout, this, &Timeline::tick);
    // The range, fps and key marks: from the curves and the timing only.
    connect(&session_, &DocumentSession::documentEdited, this, [this](const DocumentChange& change) {
        if (change.changesCurves()) refresh();
    });
    connect(&session_, &DocumentSession::historyMoved, this, [this] { setStatus(QString()); });   // "Keyed …" is stale now
    connect(&session_, &DocumentSession::currentFrameChanged, this, &Timeline::refresh);
    connect(&session_, &DocumentSession::currentNodeChanged, this, [this] {
        selected_.clear();
        refresh();
    });
    refresh();
}

Timeline::~Timeline() { timer_->stop(); }

void Timeline::setStatus(const QString& message) {
    status_ = message;
    statusLabel_->setText(message);
}

void Timeline::refresh() {
    updating_ = true;
    const Document& doc = session_.document();
    const FrameRange r = doc.frameRange();
    startSpin_->setValue(r.start);
    endSpin_->setValue(r.end);
    fpsSpin_->setValue(doc.fps());
    frameSpin_->setValue(std::round(session_.currentFrame()));
    updating_ = false;
    // Drop selected times that have no key any more.
    const auto times = keyTimes();
    std::erase_if(selected_, [&](double t) { return !std::binary_search(times.begin(), times.end(), t); });
    ruler_->update();
}

// --- transport ---------------------------------------------------------------------------

void Timeline::play() {
    if (playing_) return;
    const FrameRange r = session_.document().frameRange();
    if (session_.currentFrame() >= r.end && !loop_) session_.setCurrentFrame(r.start);
    playing_ = true;
    playTime_ = shownFrame_ = session_.currentFrame();
    clock_.start();
    lastTick_ = 0;
    timer_->start();
    playButton_->setIcon(transportIcon(Glyph::Pause, palette().color(QPalette::ButtonText)));
    emit playingChanged(true);
}

void Timeline::pause() {
    if (!playing_) return;
    playing_ = false;
    timer_->stop();
    playButton_->setIcon(transportIcon(Glyph::Play, palette().color(QPalette::ButtonText)));
    session_.setCurrentFrame(std::round(session_.currentFrame()));
    emit playingChanged(false);
}

void Timeline::togglePlay() { playing_ ? pause() : play(); }

void Timeline::setLoop(bool on) {
    loop_ = on;
    if (loopButton_->isChecked() != on) loopButton_->setChecked(on);
}

void Timeline::tick() {
    const qint64 now = clock_.elapsed();
    const double seconds = static_cast<double>(now - lastTick_) / 1000.0;
    lastTick_ = now;
    advance(seconds);
}

void Timeline::advance(double seconds) {
    const FrameRange r = session_.document().frameRange();
    // The playhead runs in continuous time; each frame start..end is shown for one frame's
    // duration, so a loop lasts (end - start + 1) frames.
    if (session_.currentFrame() != shownFrame_) playTime_ = session_.currentFrame();   // scrubbed meanwhile
    playTime_ += seconds * session_.document().fps();
    const double length = r.end - r.start + 1.0;
    if (playTime_ >= r.end + 1.0 || playTime_ < r.start) {
        if (loop_ || playTime_ < r.start) {
            playTime_ = r.start + std::fmod(std::max(0.0, playTime_ - r.start), length);
        } else {
            playTime_ = shownFrame_ = r.end;
            session_.setCurrentFrame(r.end);
            pause();
            return;
        }
    }
    shownFrame_ = std::min(playTime_, static_cast<double>(r.end));
    session_.setCurrentFrame(shownFrame_);
    if (!loop_ && playTime_ >= r.end) {
        pause();
    }
}

void Timeline::scrubTo(double frame) {
    if (!std::isfinite(frame)) return;
    session_.setCurrentFrame(std::round(frame));
}

// Stepping stays in the shot's range: past the end it stops there, or wraps to the start
// when Loop is on (and back past the start likewise).
void Timeline::stepForward() {
    pause();
    const FrameRange r = session_.document().frameRange();
    const double next = std::floor(session_.currentFrame() + 1e-9) + 1.0;
    scrubTo(next > r.end ? (loop_ && session_.currentFrame() >= r.end ? r.start : r.end) : std::max<double>(next, r.start));
}

void Timeline::stepBackward() {
    pause();
    const FrameRange r = session_.document().frameRange();
    const double prev = std::ceil(session_.currentFrame() - 1e-9) - 1.0;
    scrubTo(prev < r.start ? (loop_ && session_.currentFrame() <= r.start ? r.end : r.start) : std::min<double>(prev, r.end));
}

void Timeline::jumpToStart() {
    pause();
    scrubTo(session_.document().frameRange().start);
}

void Timeline::jumpToEnd() {
    pause();
    scrubTo(session_.document().frameRange().end);
}

// --- settings ----------------------------------------------------------------------------

bool Timeline::setFps(double fps) {
    try {
        session_.edit(tr("Set frame rate"), [&](Document& d) { d.setFps(fps); });
        return true;
    } catch (const InputError& e) {
        setStatus(qs(e.diagnostics().empty() ? e.what() : e.diagnostics().front().message));
        refresh();
        return false;
    }
}

bool Timeline::setFrameRange(int start, int end) {
    try {
        session_.edit(tr("Set frame range"), [&](Document& d) { d.setFrameRange(FrameRange{start, end}); });
        return true;
    } catch (const InputError& e) {
        setStatus(qs(e.diagnostics().empty() ? e.what() : e.diagnostics().front().message));
        refresh();
        return false;
    }
}

// --- keys --------------------------------------------------------------------------------

std::string Timeline::keyOwner() const {
    const std::string id = session_.currentNode().toStdString();
    if (!id.empty() && session_.document().findNode(id)) return id;
    return std::string(kSceneOwner);
}

std::vector<std::string> Timeline::keyChannels() const {
    const Document& doc = session_.document();
    const std::string owner = keyOwner();
    std::vector<std::string> out;
    for (const auto& [channel, curve] : doc.curves(owner)) out.push_back(channel);
    if (!out.empty()) return out;
    if (owner.empty()) {
        for (const std::string& c : doc.channels(owner))
            if (c.rfind("camera.", 0) == 0 || c.rfind("light.", 0) == 0) out.push_back(c);
        return out;
    }
    const NodeType* type = doc.typeOf(owner);
    if (!type) return out;
    for (const ParamSpec& p : type->params)
        if (p.kind == ParamKind::Number) out.push_back(p.name);
    return out;
}

std::vector<double> Timeline::keyTimes() const {
    std::vector<double> out;
    const Document& doc = session_.document();
    const std::string owner = keyOwner();
    if (!owner.empty() && !doc.findNode(owner)) return out;
    for (const auto& [channel, curve] : doc.curves(owner))
        for (const Key& k : curve.keys()) out.push_back(k.time);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

int Timeline::setKey() {
    const std::string owner = keyOwner();
    const std::vector<std::string> channels = keyChannels();
    if (channels.empty()) {
        setStatus(tr("Nothing to key"));
        return 0;
    }
    const double frame = std::round(session_.currentFrame());
    try {
        session_.edit(tr("Set key at frame %1").arg(frame), [&](Document& d) {
            // A value changed in the inspector but not keyed yet is the one to key.
            const auto& pending = session_.pendingValues();
            for (const std::string& c : channels) {
                const auto it = pending.find({owner, c});
                if (it != pending.end()) d.setKey(owner, c, frame, it->second);
                else d.keyAtFrame(owner, c, frame);
            }
        });
    } catch (const InputError& e) {
        setStatus(qs(e.diagnostics().empty() ? e.what() : e.diagnostics().front().message));
        return 0;
    }
    setStatus(tr("Keyed %n channel(s) at frame %1", nullptr, static_cast<int>(channels.size())).arg(frame));
    return static_cast<int>(channels.size());
}

int Timeline::deleteKeys() {
    const std::string owner = keyOwner();
    std::set<double> times = selected_;
    if (times.empty()) times.insert(std::round(session_.currentFrame()));
    int removed = 0;
    try {
        session_.edit(tr("Delete keys"), [&](Document& d) {
            const auto curves = d.curves(owner);   // a copy: setCurve changes the map
            for (const auto& [channel, curve] : curves) {
                Curve c = curve;
                for (std::size_t i = c.size(); i-- > 0;) {
                    if (times.count(c.key(i).time)) {
                        c.removeKey(i);
                        ++removed;
                    }
                }
                if (c.size() != curve.size()) d.setCurve(owner, channel, c);
            }
        });
    } catch (const InputError& e) {
        setStatus(qs(e.diagnostics().empty() ? e.what() : e.diagnostics().front().message));
        return 0;
    }
    selected_.clear();
    setStatus(removed ? tr("Deleted %n key(s)", nullptr, removed) : tr("No key to delete"));
    ruler_->update();
    return removed;
}

namespace {
// `curve` with its keys at `times` moved by `delta`; false when one lands on a key that
// stays (or the result is otherwise refused).
bool movedCurve(const Curve& curve, const std::set<double>& times, double delta, Curve& out) {
    std::vector<Key> keys = curve.keys();
    bool any = false;
    for (Key& k : keys) {
        if (times.count(k.time)) {
            k.time += delta;
            any = true;
        }
    }
    if (!any) {
        out = curve;
        return true;
    }
    std::stable_sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) { return a.time < b.time; });
    for (std::size_t i = 1; i < keys.size(); ++i)
        if (keys[i].time == keys[i - 1].time) return false;
    try {
        out = Curve::fromKeys(keys, curve.extrapolationBefore(), curve.extrapolationAfter(), curve.defaultValue());
    } catch (const std::invalid_argument&) {
        return false;
    }
    return true;
}
}  // namespace

bool Timeline::moveKeys(const std::set<double>& times, double delta, std::uint64_t interaction) {
    const std::string owner = keyOwner();
    const auto& source = interaction != 0 && interaction == dragInteraction_ ? dragCurves_ : session_.document().curves(owner);
    std::map<std::string, Curve, std::less<>> moved;
    for (const auto& [channel, curve] : source) {
        Curve c;
        if (!movedCurve(curve, times, delta, c)) {
            setStatus(tr("A key is already there"));
            return false;
        }
        moved[channel] = std::move(c);
    }
    try {
        session_.edit(tr("Move keys"), [&](Document& d) {
            for (const auto& [channel, curve] : moved) d.setCurve(owner, channel, curve);
        }, interaction);
    } catch (const InputError& e) {
        setStatus(qs(e.diagnostics().empty() ? e.what() : e.diagnostics().front().message));
        return false;
    }
    std::set<double> sel;
    for (double t : times) sel.insert(t + delta);
    selected_ = sel;
    ruler_->update();
    return true;
}

void Timeline::setSelectedKeyTimes(std::set<double> times) {
    selected_ = std::move(times);
    ruler_->update();
}

void Timeline::beginKeyDrag() {
    dragCurves_ = session_.document().curves(keyOwner());
    dragTimes_ = selected_;
    dragInteraction_ = session_.newInteraction();
}

void Timeline::dragKeys(double delta) {
    if (dragTimes_.empty()) return;
    if (moveKeys(dragTimes_, delta, dragInteraction_)) setStatus(delta == 0.0 ? QString() : tr("Moved keys by %1").arg(delta));
}

}  // namespace glint::ui
