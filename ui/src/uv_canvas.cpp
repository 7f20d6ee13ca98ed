// The UV canvas (glint/ui/uv_canvas.hpp).
#include "glint/ui/uv_canvas.hpp"

#include "glint/bake/layer_ops.hpp"

#include <algorithm>
#include <cmath>

#include <QAction>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QToolBar>
#include <QVBoxLayout>
#include <QWheelEvent>

#include "glint/error.hpp"
#include "glint/graph/edit_ops.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/math/angles.hpp"
#include "glint/shape/mask.hpp"
#include "glint/ui/document_session.hpp"
#include "glint/ui/style.hpp"

namespace glint::ui {

namespace {

double pointDistance(const QPointF& a, const QPointF& b) {
    const QPointF d = a - b;
    return std::sqrt(d.x() * d.x() + d.y() * d.y());
}

double segmentDistance(const QPointF& p, const QPointF& a, const QPointF& b) {
    const QPointF ab = b - a;
    const double len2 = ab.x() * ab.x() + ab.y() * ab.y();
    double t = len2 > 0.0 ? ((p.x() - a.x()) * ab.x() + (p.y() - a.y()) * ab.y()) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    return pointDistance(p, a + t * ab);
}

constexpr double kPointRadius = 5.0;
constexpr double kPickRadius = 8.0;
constexpr double kHandleRadius = 7.0;   // a press this near a gizmo handle takes it

// Points stay on the canvas vertically, v in [0, 1]; u may cross the seam (it wraps).
glm::dvec2 keepOnCanvas(const glm::dvec2& uv) { return {uv.x, std::clamp(uv.y, 0.0, 1.0)}; }

// A vertical move of the selected points of `s`, limited so none leaves [0, 1] (a point
// already outside can't go further out); the selection keeps its shape.
double clampDeltaV(const Shape& s, const std::set<UvCanvas::PointRef>& sel, double dv) {
    double lo = -1e300, hi = 1e300;
    for (const auto& [o, i] : sel) {
        const auto oi = static_cast<std::size_t>(o), ii = static_cast<std::size_t>(i);
        if (oi >= s.outlines.size() || ii >= s.outlines[oi].points.size()) continue;
        const double v = s.outlines[oi].points[ii].uv.y;
        lo = std::max(lo, std::min(0.0, -v));
        hi = std::min(hi, std::max(0.0, 1.0 - v));
    }
    return std::clamp(dv, lo, hi);
}

}  // namespace

struct UvCanvas::LayerView {
    QString id;
    QColor colour;
    std::optional<LayerSpec> spec;   // evaluated at the current frame (when it evaluates)
    std::optional<Offset> offset;    // its current (du, dv)
    Shape drawn;                     // the static shape
};

// ---------------------------------------------------------------------------------------
// UvCanvas

UvCanvas::UvCanvas(DocumentSession* session, QWidget* parent) : QWidget(parent), session_(session) {
    setObjectName(QStringLiteral("uvCanvas"));
    setFocusPolicy(Qt::StrongFocus);
    setMouseTracking(true);
    setMinimumSize(320, 180);
    setAttribute(Qt::WA_OpaquePaintEvent);
    // Undo / redo: a half-drawn outline or a modal move belongs to the state left; back to Select.
    connect(session_, &DocumentSession::historyMoved, this, [this] {
        if (modal_ != Modal::None) {
            modal_ = Modal::None;
            drag_ = Drag::None;
            interaction_ = 0;
        }
        drawing_.clear();
        if (tool_ == Tool::Draw) setTool(Tool::Select);
    });
    connect(session_, &DocumentSession::documentEdited, this, [this](const DocumentChange& change) {
        if (change.onlyMoved()) return;   // a node moved in the node editor: no shape changed
        pruneSelection();
        update();
    });
    connect(session_, &DocumentSession::currentNodeChanged, this, [this] {
        selection_.clear();
        emit selectionChanged();
        update();
    });
    connect(session_, &DocumentSession::currentFrameChanged, this, [this] { update(); });
    connect(session_, &DocumentSession::viewEyeChanged, this, [this] { update(); });
    connect(session_, &DocumentSession::pendingChanged, this, [this] { update(); });
    connect(session_, &DocumentSession::meshChanged, this, [this] { update(); });
}

UvCanvas::~UvCanvas() = default;

void UvCanvas::setTool(Tool tool) {
    if (tool == tool_) return;
    if (tool_ == Tool::Draw) drawing_.clear();
    tool_ = tool;
    setCursor(tool == Tool::Draw ? Qt::CrossCursor : Qt::ArrowCursor);
    emit toolChanged(tool);
    emit statusMessage(tool == Tool::Draw ? tr("Draw: click to add points; click the first point or press Enter to close, Esc to cancel")
                                          : tr("Select: click or box-drag points; G move, R rotate, S scale, C corner/smooth"));
    update();
}

void UvCanvas::setSnapToGrid(bool on) {
    snap_ = on;
    update();
}

QPointF UvCanvas::toWidget(const glm::dvec2& uv) const {
    return {origin_.x() + uv.x * 2.0 * scale_, origin_.y() - uv.y * scale_};
}

glm::dvec2 UvCanvas::toUv(const QPointF& p) const {
    return {(p.x() - origin_.x()) / (2.0 * scale_), (origin_.y() - p.y()) / scale_};
}

void UvCanvas::frameAll() {
    const double margin = 0.06;
    const double w = std::max(1, width());
    const double h = std::max(1, height());
    scale_ = std::min(w / (2.0 * (1.0 + 2.0 * margin)), h / (1.0 + 2.0 * margin));
    origin_ = QPointF(0.5 * w - scale_, 0.5 * h + 0.5 * scale_);
    framed_ = true;
    update();
}

void UvCanvas::zoomBy(double factor, const QPointF& about) {
    const glm::dvec2 uv = toUv(about);
    scale_ = std::clamp(scale_ * factor, 20.0, 40000.0);
    const QPointF moved = toWidget(uv);
    origin_ += about - moved;
    update();
}

void UvCanvas::resizeEvent(QResizeEvent* event) {
    QWidget::resizeEvent(event);
    frameAll();
}

QString UvCanvas::layerId() const {
    const Document& doc = session_->document();
    const QString current = session_->currentNode();
    if (!current.isEmpty()) {
        // A highlight, or an operation: the highlight its layer starts from.
        if (const auto src = layerSourceOf(doc, current.toStdString())) {
            const Node* n = doc.findNode(*src);
            if (n && n->type == node_types::kHighlight) return QString::fromStdString(*src);
        }
    }
    const auto layers = highlightLayers(doc);
    return layers.empty() ? QString() : QString::fromStdString(layers.front());
}

Shape UvCanvas::layerShape() const {
    const QString id = layerId();
    if (id.isEmpty()) return {};
    return session_->displayedShape(id.toStdString()).value_or(Shape{});
}

std::vector<UvCanvas::LayerView> UvCanvas::layers() const {
    std::vector<LayerView> out;
    const Document& doc = session_->document();
    std::shared_ptr<const Evaluated> ev;
    try {
        ev = session_->displayed();
    } catch (const std::exception&) {
    }
    const auto ids = highlightLayers(doc);
    for (std::size_t i = 0; i < ids.size(); ++i) {
        LayerView lv;
        lv.id = QString::fromStdString(ids[i]);
        lv.colour = layerColour(static_cast<int>(i));
        lv.drawn = session_->displayedShape(ids[i]).value_or(Shape{});
        if (ev) {
            for (const LayerSpec& l : ev->sphere.layers)
                if (l.name == ids[i]) {
                    lv.spec = l;
                    lv.offset = computeOffset(l.motion, ev->scene.eye, ev->scene.light, ev->sphere.origin);
                }
        }
        out.push_back(std::move(lv));
    }
    return out;
}

glm::dvec2 UvCanvas::snapped(const glm::dvec2& uv) const {
    if (!snap_) return uv;
    return {std::round(uv.x / kGridU) * kGridU, std::round(uv.y / kGridV) * kGridV};
}

std::optional<UvCanvas::PointRef> UvCanvas::pointAt(const QPointF& p, const Shape& shape) const {
    std::optional<PointRef> best;
    double bestD = kPickRadius;
    for (std::size_t o = 0; o < shape.outlines.size(); ++o)
        for (std::size_t i = 0; i < shape.outlines[o].points.size(); ++i) {
            const double d = pointDistance(p, toWidget(shape.outlines[o].points[i].uv));
            if (d <= bestD) {
                bestD = d;
                best = PointRef{static_cast<int>(o), static_cast<int>(i)};
            }
        }
    return best;
}

std::optional<std::pair<int, int>> UvCanvas::edgeAt(const QPointF& p, const Shape& shape) const {
    std::optional<std::pair<int, int>> best;
    double bestD = kPickRadius;
    for (std::size_t o = 0; o < shape.outlines.size(); ++o) {
        const auto& pts = shape.outlines[o].points;
        for (std::size_t i = 0; i < pts.size(); ++i) {
            const QPointF a = toWidget(pts[i].uv);
            const QPointF b = toWidget(pts[(i + 1) % pts.size()].uv);
            const double d = segmentDistance(p, a, b);
            if (d <= bestD) {
                bestD = d;
                best = std::pair{static_cast<int>(o), static_cast<int>(i)};
            }
        }
    }
    return best;
}

std::optional<std::pair<QString, UvCanvas::PointRef>> UvCanvas::otherLayerPointAt(const QPointF& p) const {
    const QString mine = layerId();
    const Document& doc = session_->document();
    for (const std::string& id : highlightLayers(doc)) {
        if (QString::fromStdString(id) == mine) continue;
        const Shape s = session_->displayedShape(id).value_or(Shape{});
        if (auto hit = pointAt(p, s)) return std::pair{QString::fromStdString(id), *hit};
    }
    return std::nullopt;
}

void UvCanvas::setSelection(std::set<PointRef> selection) {
    selection_ = std::move(selection);
    pruneSelection();
    emit selectionChanged();
    update();
}

void UvCanvas::selectAll() {
    std::set<PointRef> all;
    const Shape s = layerShape();
    for (std::size_t o = 0; o < s.outlines.size(); ++o)
        for (std::size_t i = 0; i < s.outlines[o].points.size(); ++i)
            all.insert({static_cast<int>(o), static_cast<int>(i)});
    setSelection(std::move(all));
}

void UvCanvas::clearSelection() { setSelection({}); }

void UvCanvas::pruneSelection() {
    const Shape s = layerShape();
    bool changed = false;
    for (auto it = selection_.begin(); it != selection_.end();) {
        const bool ok = it->first >= 0 && static_cast<std::size_t>(it->first) < s.outlines.size() && it->second >= 0 &&
                        static_cast<std::size_t>(it->second) < s.outlines[static_cast<std::size_t>(it->first)].points.size();
        if (ok) {
            ++it;
        } else {
            it = selection_.erase(it);
            changed = true;
        }
    }
    if (changed) emit selectionChanged();
}

void UvCanvas::editShape(const QString& text, const std::function<void(Shape&)>& fn, std::uint64_t interaction) {
    const std::string current = layerId().toStdString();
    if (!current.empty()) {
        // The shape as shown (at this frame, values not keyed yet in): the edit keeps the
        // curves on their points; an animated coordinate follows the key rule.
        const Shape before = layerShape();
        Shape edited = before;
        fn(edited);
        const ShapeEditAtFrame split = splitShapeEdit(session_->document(), current, before, edited);
        DocumentSession::AtFrame done;
        try {
            done = session_->setChannelsAtFrame(text, current, split.animated, interaction, [&](Document& d) {
                d.setParam(current, "shape", split.staticShape);
            });
        } catch (const InputError& e) {
            emit statusMessage(QString::fromStdString(e.diagnostics().front().format()));
            return;
        }
        if (!done.pending.empty()) {
            emit statusMessage(tr("%1: animated points changed at frame %2, not keyed (K keys them; changing frame "
                                  "drops the change)")
                                   .arg(text)
                                   .arg(session_->currentFrame()));
        } else if (!done.keyed.empty()) {
            emit statusMessage(tr("%1: keys of animated points moved at frame %2").arg(text).arg(session_->currentFrame()));
        }
        return;
    }
    std::string created, origin;
    try {
        session_->edit(
            text,
            [&](Document& d) {
                const std::string id = created = addHighlightLayer(d, "highlight", {}, &origin);
                Shape s = std::get<Shape>(*d.param(id, "shape"));
                fn(s);
                d.setParam(id, "shape", s);
            },
            interaction);
    } catch (const InputError& e) {
        emit statusMessage(QString::fromStdString(e.diagnostics().front().format()));
        return;
    }
    if (!created.empty()) {
        session_->setLayerNote(QString::fromStdString(created), tr("New layer: %1").arg(QString::fromStdString(origin)));
        session_->setCurrentNode(QString::fromStdString(created));
    }
}

glm::dvec2 UvCanvas::selectionCentre(const Shape& shape) const {
    glm::dvec2 lo(1e300), hi(-1e300);
    for (const auto& [o, i] : selection_) {
        const glm::dvec2 uv = shape.outlines[static_cast<std::size_t>(o)].points[static_cast<std::size_t>(i)].uv;
        lo = glm::min(lo, uv);
        hi = glm::max(hi, uv);
    }
    return 0.5 * (lo + hi);
}

void UvCanvas::applyTransform(const QString& text, const std::function<glm::dvec2(const glm::dvec2&)>& map,
                              std::uint64_t interaction) {
    if (selection_.empty()) return;
    const auto sel = selection_;
    editShape(
        text,
        [&](Shape& s) {
            for (const auto& [o, i] : sel) {
                auto& p = s.outlines[static_cast<std::size_t>(o)].points[static_cast<std::size_t>(i)];
                p.uv = keepOnCanvas(map(p.uv));
            }
        },
        interaction);
}

void UvCanvas::moveSelection(const glm::dvec2& delta, std::uint64_t interaction) {
    const glm::dvec2 d{delta.x, clampDeltaV(layerShape(), selection_, delta.y)};
    applyTransform(tr("Move points"), [&](const glm::dvec2& uv) { return uv + d; }, interaction);
}

std::optional<glm::dvec2> UvCanvas::selectionPosition() const {
    if (selection_.empty()) return std::nullopt;
    return selectionCentre(layerShape());
}

void UvCanvas::setSelectionPosition(std::optional<double> u, std::optional<double> v) {
    const auto at = selectionPosition();
    if (!at) return;
    moveSelection({u ? *u - at->x : 0.0, v ? *v - at->y : 0.0});
}

// Rotations and scales act in the canvas's square-pixel space (2u, v), so that they look
// the same on screen as they do on the sphere's equator.
void UvCanvas::rotateSelection(double degrees, std::uint64_t interaction) {
    const glm::dvec2 c = selectionCentre(layerShape());
    const double a = degrees * kPi / 180.0;
    const double cs = std::cos(a), sn = std::sin(a);
    applyTransform(
        tr("Rotate points"),
        [&](const glm::dvec2& uv) {
            const glm::dvec2 d{2.0 * (uv.x - c.x), uv.y - c.y};
            const glm::dvec2 r{cs * d.x - sn * d.y, sn * d.x + cs * d.y};
            return glm::dvec2{c.x + 0.5 * r.x, c.y + r.y};
        },
        interaction);
}

void UvCanvas::scaleSelection(double factor, std::uint64_t interaction) {
    const glm::dvec2 c = selectionCentre(layerShape());
    applyTransform(tr("Scale points"), [&](const glm::dvec2& uv) { return c + factor * (uv - c); }, interaction);
}

void UvCanvas::deleteSelection() {
    if (selection_.empty()) return;
    const auto sel = selection_;
    selection_.clear();
    editShape(tr("Delete points"), [&](Shape& s) {
        for (auto it = sel.rbegin(); it != sel.rend(); ++it) {
            auto& pts = s.outlines[static_cast<std::size_t>(it->first)].points;
            pts.erase(pts.begin() + it->second);
        }
        // An outline left with fewer than three points goes entirely.
        std::erase_if(s.outlines, [](const Outline& o) { return o.points.size() < limits::kMinPointsPerOutline; });
    });
    emit selectionChanged();
}

void UvCanvas::toggleSmooth() {
    if (selection_.empty()) return;
    const Shape s0 = layerShape();
    bool anyCorner = false;
    for (const auto& [o, i] : selection_)
        anyCorner = anyCorner || !s0.outlines[static_cast<std::size_t>(o)].points[static_cast<std::size_t>(i)].smooth;
    const auto sel = selection_;
    editShape(anyCorner ? tr("Make points smooth") : tr("Make points corners"), [&](Shape& s) {
        for (const auto& [o, i] : sel) s.outlines[static_cast<std::size_t>(o)].points[static_cast<std::size_t>(i)].smooth = anyCorner;
    });
}

void UvCanvas::setSelectionWeight(double weight) {
    if (selection_.empty()) return;
    const auto sel = selection_;
    editShape(tr("Set point weight"), [&](Shape& s) {
        for (const auto& [o, i] : sel) s.outlines[static_cast<std::size_t>(o)].points[static_cast<std::size_t>(i)].weight = weight;
    });
}

int UvCanvas::keySelectedPoints() {
    const std::string id = layerId().toStdString();
    if (id.empty() || selection_.empty()) {
        emit statusMessage(tr("Select points to key them"));
        return 0;
    }
    const Shape shown = layerShape();
    const Node* node = session_->document().findNode(id);
    const double frame = std::round(session_->currentFrame());
    std::vector<std::pair<std::string, double>> keys;
    for (const auto& [o, i] : selection_) {
        const ControlPoint& cp = shown.outlines[static_cast<std::size_t>(o)].points[static_cast<std::size_t>(i)];
        keys.emplace_back(pointChannelName("shape", cp.id, 0), cp.uv.x);
        keys.emplace_back(pointChannelName("shape", cp.id, 1), cp.uv.y);
        const std::string w = pointChannelName("shape", cp.id, 2);
        if (node && node->animation.contains(w)) keys.emplace_back(w, cp.weight);
    }
    try {
        session_->edit(tr("Key points"), [&](Document& d) {
            for (const auto& [channel, value] : keys) d.setKey(id, channel, frame, value);
        });
    } catch (const InputError& e) {
        emit statusMessage(QString::fromStdString(e.diagnostics().front().format()));
        return 0;
    }
    emit statusMessage(tr("Keyed %n point(s) at frame %1", nullptr, static_cast<int>(selection_.size())).arg(frame));
    return static_cast<int>(selection_.size());
}

QString UvCanvas::pointKeyState(const PointRef& ref) const {
    const std::string id = layerId().toStdString();
    const Node* node = id.empty() ? nullptr : session_->document().findNode(id);
    const Shape shown = layerShape();
    if (!node || ref.first < 0 || static_cast<std::size_t>(ref.first) >= shown.outlines.size()) return {};
    const auto& pts = shown.outlines[static_cast<std::size_t>(ref.first)].points;
    if (ref.second < 0 || static_cast<std::size_t>(ref.second) >= pts.size()) return {};
    const std::uint32_t pid = pts[static_cast<std::size_t>(ref.second)].id;
    const double frame = session_->currentFrame();
    bool animated = false, keyed = false, changed = false;
    for (int f = 0; f < 3; ++f) {
        const std::string ch = pointChannelName("shape", pid, f);
        const auto it = node->animation.find(ch);
        if (it == node->animation.end()) continue;
        animated = true;
        keyed = keyed || it->second.findKey(frame).has_value();
        changed = changed || session_->pendingValues().contains({id, ch});
    }
    return changed ? QStringLiteral("changed") : keyed ? QStringLiteral("keyed")
                   : animated ? QStringLiteral("animated") : QStringLiteral("none");
}

bool UvCanvas::closePendingOutline() {
    if (drawing_.size() < limits::kMinPointsPerOutline) {
        emit statusMessage(tr("An outline needs at least 3 points"));
        return false;
    }
    Outline outline;
    for (const glm::dvec2& uv : drawing_) outline.points.push_back({uv, 1.0, false});
    drawing_.clear();
    std::size_t index = 0;
    editShape(tr("Draw outline"), [&](Shape& s) {
        index = s.outlines.size();
        s.outlines.push_back(outline);
    });
    std::set<PointRef> sel;
    for (std::size_t i = 0; i < outline.points.size(); ++i)
        sel.insert({static_cast<int>(index), static_cast<int>(i)});
    setSelection(std::move(sel));
    update();
    return true;
}

void UvCanvas::cancelPendingOutline() {
    drawing_.clear();
    update();
}

void UvCanvas::insertPoint(int outline, int afterPoint, const glm::dvec2& uv) {
    bool smooth = false;
    editShape(tr("Insert point"), [&](Shape& s) {
        auto& pts = s.outlines.at(static_cast<std::size_t>(outline)).points;
        const std::size_t a = static_cast<std::size_t>(afterPoint);
        smooth = pts.at(a).smooth && pts.at((a + 1) % pts.size()).smooth;
        const double w = 0.5 * (pts[a].weight + pts[(a + 1) % pts.size()].weight);
        pts.insert(pts.begin() + afterPoint + 1, ControlPoint{uv, w, smooth});
    });
    setSelection({{outline, afterPoint + 1}});
}

// --- the operation gizmo (rotate, scale, split) ---------------------------------------

std::optional<UvCanvas::Gizmo> UvCanvas::gizmo() const {
    const QString current = session_->currentNode();
    if (current.isEmpty()) return std::nullopt;
    const Document& doc = session_->document();
    const Node* n = doc.findNode(current.toStdString());
    if (!n || (n->type != node_types::kRotate && n->type != node_types::kScale && n->type != node_types::kSplit))
        return std::nullopt;
    Gizmo g;
    g.node = n->id;
    g.type = n->type;
    const double frame = session_->currentFrame();
    const auto value = [&](const char* channel) {
        const auto it = session_->pendingValues().find({g.node, channel});
        return it != session_->pendingValues().end() ? it->second : doc.channelValue(g.node, channel, frame);
    };
    g.pivot = {value("pivot_u"), value("pivot_v")};
    g.angle = value("angle");
    if (g.type == node_types::kScale) g.scale = value("scale");
    if (g.type == node_types::kSplit) g.gap = value("gap");
    return g;
}

namespace {

// The unit direction of `degrees` on the widget (the isotropic frame (2u, v) is square
// on the canvas; widget y runs down).
QPointF widgetDirection(double degrees) {
    const double a = degrees * kPi / 180.0;
    return {std::cos(a), -std::sin(a)};
}

// The angle (degrees, counter-clockwise) of a widget vector.
double widgetAngle(const QPointF& d) { return std::atan2(-d.y(), d.x()) * 180.0 / kPi; }

}  // namespace

std::optional<QPointF> UvCanvas::gizmoPivotPos() const {
    const auto g = gizmo();
    if (!g) return std::nullopt;
    return toWidget(g->pivot);
}

std::optional<QPointF> UvCanvas::gizmoAnglePos() const {
    const auto g = gizmo();
    if (!g) return std::nullopt;
    return toWidget(g->pivot) + kGizmoArm * widgetDirection(g->angle);
}

std::optional<QPointF> UvCanvas::gizmoAmountPos() const {
    const auto g = gizmo();
    if (!g || g->type == node_types::kRotate) return std::nullopt;
    const QPointF c = toWidget(g->pivot);
    const QPointF dir = widgetDirection(g->angle);
    if (g->type == node_types::kScale) return c - 0.5 * kGizmoArm * std::clamp(g->scale, 0.0, 3.0) * dir;
    // Split: on the gap edge at +gap/2 along the normal, on the far side from the knob.
    const QPointF normal = QPointF(-dir.y(), dir.x()) * -1.0;
    return c - 1.2 * kGizmoArm * dir + 0.5 * g->gap * scale_ * normal;
}

void UvCanvas::setOperationChannels(const std::string& node, const std::vector<std::pair<std::string, double>>& values,
                                    const QString& text, std::uint64_t interaction) {
    const double frame = session_->currentFrame();
    DocumentSession::AtFrame done;
    try {
        done = session_->setChannelsAtFrame(text, node, values, interaction);
    } catch (const InputError& e) {
        emit statusMessage(QString::fromStdString(e.diagnostics().front().format()));
        return;
    }
    const auto& pending = done.pending;
    const bool keyed = !done.keyed.empty();
    QStringList parts;
    for (const auto& [channel, value] : values)
        parts << QStringLiteral("%1 %2").arg(QString::fromStdString(channel)).arg(value, 0, 'f', channel == "angle" ? 1 : 4);
    QString msg = tr("%1 %2: %3").arg(text, QString::fromStdString(node), parts.join(QStringLiteral("  ")));
    if (!pending.empty()) msg += tr("   (changed, not keyed: key it in the inspector; changing frame drops it)");
    else if (keyed) msg += tr("   (key at frame %1)").arg(frame);
    emit statusMessage(msg);
}

void UvCanvas::paintGizmo(QPainter& p, const Gizmo& g, const std::optional<glm::dvec2>& shift) const {
    const QPointF c = toWidget(g.pivot);
    const QColor accent(255, 214, 90);
    const QColor dark(20, 20, 24, 200);
    const auto handle = [&](const QPointF& at, double r, const QColor& col, double width) {
        p.setBrush(Qt::NoBrush);
        p.setPen(QPen(dark, width + 2.0));
        p.drawEllipse(at, r, r);
        p.setPen(QPen(col, width));
        p.drawEllipse(at, r, r);
        p.drawLine(at + QPointF(-r - 3.0, 0.0), at + QPointF(r + 3.0, 0.0));
        p.drawLine(at + QPointF(0.0, -r - 3.0), at + QPointF(0.0, r + 3.0));
    };
    // Where the pivot is for the current shift (the operation turns about it), faint.
    if (shift) {
        const glm::dvec2 at = g.pivot + glm::dvec2(shift->x - std::floor(shift->x), shift->y);
        const QPointF s = toWidget(at);
        if (pointDistance(s, c) > 1.0) {
            p.setPen(QPen(QColor(255, 214, 90, 70), 1.0, Qt::DotLine));
            p.drawLine(c, s);
        }
        handle(s, 4.0, QColor(255, 214, 90, 110), 1.0);
    }
    const QPointF dir = widgetDirection(g.angle);
    const QPointF knob = c + kGizmoArm * dir;
    p.setBrush(Qt::NoBrush);
    if (g.type == node_types::kRotate) {
        // The u direction for reference, and the arc of the turn.
        p.setPen(QPen(QColor(255, 214, 90, 90), 1.0, Qt::DashLine));
        p.drawLine(c, c + QPointF(kGizmoArm, 0.0));
        const double r = 0.45 * kGizmoArm;
        const double span = std::clamp(g.angle, -360.0, 360.0);
        p.setPen(QPen(QColor(255, 214, 90, 160), 1.0));
        p.drawArc(QRectF(c.x() - r, c.y() - r, 2 * r, 2 * r), 0, static_cast<int>(std::lround(span * 16.0)));
    } else if (g.type == node_types::kSplit) {
        // The cut line across the pivot and the two gap edges at +-gap/2 along its normal
        // (v units in the isotropic frame: gap/2 * scale_ pixels).
        const QPointF across = 2.5 * kGizmoArm * dir;
        const QPointF normal = QPointF(-dir.y(), dir.x()) * -1.0;   // (-sin, cos) on the widget: y down
        p.setPen(QPen(QColor(dark), 3.0));
        p.drawLine(c - across, c + across);
        p.setPen(QPen(QColor(255, 214, 90, 200), 1.0, Qt::DashLine));
        p.drawLine(c - across, c + across);
        if (g.gap > 0.0) {
            const QPointF off = 0.5 * g.gap * scale_ * normal;
            p.setPen(QPen(QColor(140, 230, 255, 200), 1.0));
            for (const double sgn : {1.0, -1.0}) p.drawLine(c - across + sgn * off, c + across + sgn * off);
        }
    } else {
        // The scale's axis across the pivot; ticks where its ends go at this scale.
        const QPointF across = 1.5 * kGizmoArm * dir;
        p.setPen(QPen(QColor(255, 214, 90, 110), 1.0, Qt::DashLine));
        p.drawLine(c - across, c + across);
        const QPointF normal(-dir.y(), dir.x());
        p.setPen(QPen(QColor(140, 230, 255, 220), 1.5));
        for (const double sgn : {1.0, -1.0}) {
            const QPointF at = c + sgn * 0.5 * kGizmoArm * std::clamp(g.scale, 0.0, 3.0) * dir;
            p.drawLine(at - 5.0 * normal, at + 5.0 * normal);
        }
    }
    // The amount handle (scale or gap), a small square.
    if (const auto at = gizmoAmountPos()) {
        p.setPen(QPen(dark, 1.2));
        p.setBrush(QColor(140, 230, 255));
        p.drawRect(QRectF(at->x() - 4.0, at->y() - 4.0, 8.0, 8.0));
        p.setBrush(Qt::NoBrush);
    }
    // The arm and its knob.
    p.setPen(QPen(dark, 3.0));
    p.drawLine(c, knob);
    p.setPen(QPen(accent, 1.5));
    p.drawLine(c, knob);
    p.setPen(QPen(dark, 1.2));
    p.setBrush(accent);
    p.drawEllipse(knob, 5.0, 5.0);
    handle(c, 6.0, accent, 1.5);
    // Read-out by the knob.
    QString text = QStringLiteral("%1°").arg(g.angle, 0, 'f', 1);
    if (g.type == node_types::kScale) text += QStringLiteral("  ×%1").arg(g.scale, 0, 'f', 2);
    if (g.type == node_types::kSplit) text += tr("  gap %1").arg(g.gap, 0, 'f', 3);
    p.setPen(QColor(255, 236, 170));
    p.drawText(knob + QPointF(9.0, dir.y() > 0.0 ? 14.0 : -6.0), text);
}

// --- modal transforms (G, R, S) --------------------------------------------------------

void UvCanvas::startModal(Modal modal) {
    if (selection_.empty()) return;
    modal_ = modal;
    drag_ = Drag::Modal;
    pressPos_ = mouse_;
    dragStartShape_ = layerShape();
    interaction_ = session_->newInteraction();
    emit statusMessage(modal == Modal::Grab     ? tr("Move: move the mouse, click or Enter to confirm, Esc to cancel")
                       : modal == Modal::Rotate ? tr("Rotate: move the mouse around the selection, click or Enter to confirm")
                                                : tr("Scale: move the mouse from the selection, click or Enter to confirm"));
}

void UvCanvas::updateModal(const QPointF& mouse) {
    const auto sel = selection_;
    const Shape start = dragStartShape_;
    std::function<glm::dvec2(const glm::dvec2&)> map;
    if (modal_ == Modal::Grab) {
        glm::dvec2 delta = toUv(mouse) - toUv(pressPos_);
        if (snap_) delta = {std::round(delta.x / kGridU) * kGridU, std::round(delta.y / kGridV) * kGridV};
        delta.y = clampDeltaV(start, sel, delta.y);
        map = [delta](const glm::dvec2& uv) { return uv + delta; };
    } else {
        selection_ = sel;
        const glm::dvec2 c = selectionCentre(start);
        const QPointF cw = toWidget(c);
        const QPointF a = pressPos_ - cw, b = mouse - cw;
        if (modal_ == Modal::Rotate) {
            double ang = std::atan2(-b.y(), b.x()) - std::atan2(-a.y(), a.x());
            if (snap_) ang = std::round(ang / (kPi / 12.0)) * (kPi / 12.0);
            const double cs = std::cos(ang), sn = std::sin(ang);
            map = [=](const glm::dvec2& uv) {
                const glm::dvec2 d{2.0 * (uv.x - c.x), uv.y - c.y};
                return glm::dvec2{c.x + 0.5 * (cs * d.x - sn * d.y), c.y + sn * d.x + cs * d.y};
            };
        } else {
            const double la = std::max(1.0, pointDistance(pressPos_, cw));
            double f = pointDistance(mouse, cw) / la;
            if (snap_) f = std::round(f * 10.0) / 10.0;
            map = [=](const glm::dvec2& uv) { return c + f * (uv - c); };
        }
    }
    editShape(
        modal_ == Modal::Grab ? tr("Move points") : modal_ == Modal::Rotate ? tr("Rotate points") : tr("Scale points"),
        [&](Shape& s) {
            s = start;
            for (const auto& [o, i] : sel) {
                auto& p = s.outlines[static_cast<std::size_t>(o)].points[static_cast<std::size_t>(i)];
                p.uv = keepOnCanvas(map(p.uv));
            }
        },
        interaction_);
}

void UvCanvas::endModal(bool accept) {
    if (modal_ == Modal::None) return;
    if (!accept) {
        const Shape start = dragStartShape_;
        editShape(tr("Move points"), [&](Shape& s) { s = start; }, interaction_);
    }
    modal_ = Modal::None;
    drag_ = Drag::None;
    if (interaction_ != 0) session_->endInteraction();
    interaction_ = 0;
    update();
}

// --- mouse and keys ---------------------------------------------------------------------

void UvCanvas::mousePressEvent(QMouseEvent* event) {
    const QPointF p = event->position();
    mouse_ = p;
    setFocus(Qt::MouseFocusReason);
    if (drag_ == Drag::Modal) {
        endModal(event->button() == Qt::LeftButton);
        return;
    }
    if (event->button() == Qt::MiddleButton ||
        (event->button() == Qt::LeftButton && (event->modifiers() & Qt::AltModifier))) {
        drag_ = Drag::Pan;
        pressPos_ = p;
        setCursor(Qt::ClosedHandCursor);
        return;
    }
    if (event->button() == Qt::RightButton) {
        if (tool_ == Tool::Draw && !drawing_.empty()) cancelPendingOutline();
        return;
    }
    if (event->button() != Qt::LeftButton) return;

    if (tool_ == Tool::Draw) {
        if (drawing_.size() >= limits::kMinPointsPerOutline && pointDistance(p, toWidget(drawing_.front())) <= kPickRadius) {
            closePendingOutline();
            return;
        }
        drawing_.push_back(keepOnCanvas(snapped(toUv(p))));
        update();
        return;
    }

    // The operation gizmo's handles, before the points when the press is right on one.
    if (const auto g = gizmo()) {
        const QPointF c = toWidget(g->pivot);
        const double dc = pointDistance(p, c);
        const double dk = pointDistance(p, c + kGizmoArm * widgetDirection(g->angle));
        if (std::min(dc, dk) <= kHandleRadius) {
            drag_ = dk < dc ? Drag::GizmoAngle : Drag::GizmoPivot;
            gizmoStart_ = g;
            pressPos_ = p;
            interaction_ = session_->newInteraction();
            emit statusMessage(drag_ == Drag::GizmoAngle ? tr("Drag to turn the angle of %1").arg(QString::fromStdString(g->node))
                                                         : tr("Drag to move the pivot of %1").arg(QString::fromStdString(g->node)));
            return;
        }
        if (const auto at = gizmoAmountPos(); at && pointDistance(p, *at) <= kHandleRadius) {
            drag_ = Drag::GizmoAmount;
            gizmoStart_ = g;
            pressPos_ = p;
            interaction_ = session_->newInteraction();
            emit statusMessage(g->type == node_types::kScale
                                   ? tr("Drag along the axis to set the scale of %1").arg(QString::fromStdString(g->node))
                                   : tr("Drag across the cut to set the gap of %1").arg(QString::fromStdString(g->node)));
            return;
        }
    }

    const Shape shape = layerShape();
    const bool shift = (event->modifiers() & (Qt::ShiftModifier | Qt::ControlModifier)) != 0;
    if (auto hit = pointAt(p, shape)) {
        if (shift) {
            auto sel = selection_;
            if (!sel.erase(*hit)) sel.insert(*hit);
            setSelection(std::move(sel));
            if (!selection_.contains(*hit)) return;
        } else if (!selection_.contains(*hit)) {
            setSelection({*hit});
        }
        drag_ = Drag::Points;
        dragAnchor_ = *hit;
        dragStartShape_ = shape;
        pressPos_ = p;
        interaction_ = session_->newInteraction();
        return;
    }
    if (auto other = otherLayerPointAt(p)) {
        session_->setCurrentNode(other->first);
        setSelection({other->second});
        drag_ = Drag::Points;
        dragAnchor_ = other->second;
        dragStartShape_ = layerShape();
        pressPos_ = p;
        interaction_ = session_->newInteraction();
        return;
    }
    drag_ = Drag::Box;
    pressPos_ = p;
    boxStartSelection_ = shift ? selection_ : std::set<PointRef>{};
    if (!shift) setSelection({});
}

void UvCanvas::mouseMoveEvent(QMouseEvent* event) {
    const QPointF p = event->position();
    const QPointF last = mouse_;
    mouse_ = p;
    switch (drag_) {
        case Drag::Pan:
            origin_ += p - last;
            update();
            return;
        case Drag::Modal:
            updateModal(p);
            return;
        case Drag::Points: {
            if (!dragAnchor_) return;
            const auto& anchor = dragStartShape_.outlines[static_cast<std::size_t>(dragAnchor_->first)]
                                     .points[static_cast<std::size_t>(dragAnchor_->second)];
            const glm::dvec2 target = snapped(anchor.uv + (toUv(p) - toUv(pressPos_)));
            const auto sel = selection_;
            const Shape start = dragStartShape_;
            const glm::dvec2 delta{target.x - anchor.uv.x, clampDeltaV(start, sel, target.y - anchor.uv.y)};
            editShape(
                tr("Move points"),
                [&](Shape& s) {
                    s = start;
                    for (const auto& [o, i] : sel)
                        s.outlines[static_cast<std::size_t>(o)].points[static_cast<std::size_t>(i)].uv += delta;
                },
                interaction_);
            return;
        }
        case Drag::GizmoPivot: {
            if (!gizmoStart_) return;
            const glm::dvec2 to = keepOnCanvas(snapped(gizmoStart_->pivot + (toUv(p) - toUv(pressPos_))));
            setOperationChannels(gizmoStart_->node, {{"pivot_u", to.x}, {"pivot_v", to.y}}, tr("Move pivot"), interaction_);
            update();
            return;
        }
        case Drag::GizmoAngle: {
            if (!gizmoStart_) return;
            // Turned by as much as the mouse turned about the pivot since the press; taken
            // the whole turn nearest the value shown, so that it runs on past +-180.
            const QPointF c = toWidget(gizmoStart_->pivot);
            double a = gizmoStart_->angle + widgetAngle(p - c) - widgetAngle(pressPos_ - c);
            const auto now = gizmo();
            const double ref = now ? now->angle : gizmoStart_->angle;
            a -= 360.0 * std::round((a - ref) / 360.0);
            if (snap_) a = std::round(a / 15.0) * 15.0;
            a = std::clamp(a, -3600.0, 3600.0);
            setOperationChannels(gizmoStart_->node, {{"angle", a}}, tr("Set angle"), interaction_);
            update();
            return;
        }
        case Drag::GizmoAmount: {
            if (!gizmoStart_) return;
            // The handle follows the mouse along the axis (scale) or across the cut (gap).
            const QPointF c = toWidget(gizmoStart_->pivot);
            const QPointF dir = widgetDirection(gizmoStart_->angle);
            const QPointF d = p - c;
            if (gizmoStart_->type == node_types::kScale) {
                double k = -(d.x() * dir.x() + d.y() * dir.y()) / (0.5 * kGizmoArm);
                if (snap_) k = std::round(k * 10.0) / 10.0;
                setOperationChannels(gizmoStart_->node, {{"scale", std::clamp(k, 0.05, 20.0)}}, tr("Set scale"), interaction_);
            } else {
                const QPointF normal = QPointF(-dir.y(), dir.x()) * -1.0;
                double gap = 2.0 * std::abs(d.x() * normal.x() + d.y() * normal.y()) / scale_;
                if (snap_) gap = std::round(gap / 0.005) * 0.005;
                setOperationChannels(gizmoStart_->node, {{"gap", std::clamp(gap, 0.0, 0.5)}}, tr("Set gap"), interaction_);
            }
            update();
            return;
        }
        case Drag::Box: {
            const QRectF box = QRectF(pressPos_, p).normalized();
            auto sel = boxStartSelection_;
            const Shape s = layerShape();
            for (std::size_t o = 0; o < s.outlines.size(); ++o)
                for (std::size_t i = 0; i < s.outlines[o].points.size(); ++i)
                    if (box.contains(toWidget(s.outlines[o].points[i].uv)))
                        sel.insert({static_cast<int>(o), static_cast<int>(i)});
            if (sel != selection_) {
                selection_ = std::move(sel);
                emit selectionChanged();
            }
            update();
            return;
        }
        case Drag::None:
            break;
    }
    if (tool_ == Tool::Draw) update();
    const glm::dvec2 uv = toUv(p);
    emit statusMessage(QStringLiteral("u %1  v %2").arg(uv.x, 0, 'f', 4).arg(uv.y, 0, 'f', 4));
}

void UvCanvas::mouseReleaseEvent(QMouseEvent* event) {
    if (drag_ == Drag::Modal) return;
    if (drag_ == Drag::Pan) setCursor(tool_ == Tool::Draw ? Qt::CrossCursor : Qt::ArrowCursor);
    drag_ = Drag::None;
    dragAnchor_.reset();
    gizmoStart_.reset();
    if (interaction_ != 0) session_->endInteraction();   // the preview refines now
    interaction_ = 0;
    update();
    QWidget::mouseReleaseEvent(event);
}

void UvCanvas::mouseDoubleClickEvent(QMouseEvent* event) {
    const QPointF p = event->position();
    if (event->button() != Qt::LeftButton) return;
    if (tool_ == Tool::Draw) {
        // The first click of the double click added the point; the second closes.
        if (drawing_.size() >= limits::kMinPointsPerOutline) closePendingOutline();
        return;
    }
    const Shape shape = layerShape();
    if (pointAt(p, shape)) return;
    if (auto edge = edgeAt(p, shape)) insertPoint(edge->first, edge->second, snapped(toUv(p)));
}

void UvCanvas::wheelEvent(QWheelEvent* event) {
    const double steps = event->angleDelta().y() / 120.0;
    if (steps != 0.0) zoomBy(std::pow(1.15, steps), event->position());
    event->accept();
}

void UvCanvas::keyPressEvent(QKeyEvent* event) {
    const int key = event->key();
    if (drag_ == Drag::Modal) {
        if (key == Qt::Key_Escape) endModal(false);
        else if (key == Qt::Key_Return || key == Qt::Key_Enter) endModal(true);
        return;
    }
    if (tool_ == Tool::Draw) {
        if (key == Qt::Key_Return || key == Qt::Key_Enter) {
            closePendingOutline();
            return;
        }
        if (key == Qt::Key_Escape) {
            if (drawing_.empty()) setTool(Tool::Select);
            else cancelPendingOutline();
            return;
        }
        if (key == Qt::Key_Backspace && !drawing_.empty()) {
            drawing_.pop_back();
            update();
            return;
        }
    }
    const bool plain = (event->modifiers() & (Qt::ControlModifier | Qt::AltModifier | Qt::MetaModifier)) == 0;
    if (plain) {
        switch (key) {
            case Qt::Key_Delete:
            case Qt::Key_Backspace: deleteSelection(); return;
            case Qt::Key_Escape: clearSelection(); return;
            case Qt::Key_G: startModal(Modal::Grab); return;
            case Qt::Key_R: startModal(Modal::Rotate); return;
            case Qt::Key_S: startModal(Modal::Scale); return;
            case Qt::Key_C: toggleSmooth(); return;
            case Qt::Key_K: keySelectedPoints(); return;
            case Qt::Key_A: selectAll(); return;
            case Qt::Key_P: setTool(Tool::Draw); return;
            case Qt::Key_V: setTool(Tool::Select); return;
            case Qt::Key_Home: frameAll(); return;
            default: break;
        }
    }
    QWidget::keyPressEvent(event);
}

// --- painting ---------------------------------------------------------------------------

QRectF UvCanvas::uvRect(double u0, double v0, double u1, double v1) const {
    return QRectF(toWidget({u0, v1}), toWidget({u1, v0}));
}

const UvCanvas::MaskCache& UvCanvas::maskImage(const QString& id, const Shape& shape, double softness,
                                               const QColor& colour) const {
    // From the session's store: the preview's draft frame samples the same masks.
    const MaskStore::Held held = session_->maskStore()->get(shape, softness, DocumentSession::kCanvasMaskHeight);
    MaskCache& c = masks_[id];
    if (c.revision == held.revision && c.colour == colour.rgba() && !c.image.isNull()) return c;
    c.revision = held.revision;
    c.colour = colour.rgba();
    const MaskRaster& m = *held.mask;
    c.rowBegin = m.rowBegin;
    c.rows = m.empty() ? 0 : m.rowCount;
    if (c.rows == 0) {
        c.image = QImage(1, 1, QImage::Format_ARGB32_Premultiplied);
        c.image.fill(Qt::transparent);
        return c;
    }
    QImage img(m.width, m.rowCount, QImage::Format_ARGB32_Premultiplied);
    for (int r = 0; r < m.rowCount; ++r) {
        auto* line = reinterpret_cast<QRgb*>(img.scanLine(m.rowCount - 1 - r));   // v up
        for (int x = 0; x < m.width; ++x) {
            const float a = m.values[static_cast<std::size_t>(r) * static_cast<std::size_t>(m.width) + static_cast<std::size_t>(x)];
            const int alpha = static_cast<int>(std::lround(std::clamp(a, 0.0f, 1.0f) * 140.0f));
            line[x] = qPremultiply(qRgba(colour.red(), colour.green(), colour.blue(), alpha));
        }
    }
    c.image = std::move(img);
    return c;
}

void UvCanvas::updateBackdrop() const {
    const qreal dpr = devicePixelRatioF();
    if (backdrop_.size == size() && backdrop_.dpr == dpr && backdrop_.scale == scale_ && backdrop_.origin == origin_ &&
        backdrop_.snap == snap_ && backdrop_.font == font() && !backdrop_.under.isNull())
        return;
    backdrop_.size = size();
    backdrop_.dpr = dpr;
    backdrop_.scale = scale_;
    backdrop_.origin = origin_;
    backdrop_.snap = snap_;
    backdrop_.font = font();
    const QSize pixels(std::max(1, static_cast<int>(std::lround(width() * dpr))),
                       std::max(1, static_cast<int>(std::lround(height() * dpr))));
    backdrop_.under = QImage(pixels, QImage::Format_ARGB32_Premultiplied);
    backdrop_.under.setDevicePixelRatio(dpr);
    {
        QPainter p(&backdrop_.under);
        p.setRenderHint(QPainter::Antialiasing);
        p.fillRect(rect(), QColor(24, 25, 29));
        // The sphere's texture space and its wrapped copies on either side.
        p.fillRect(uvRect(-1.0, 0.0, 0.0, 1.0), QColor(33, 34, 40));
        p.fillRect(uvRect(1.0, 0.0, 2.0, 1.0), QColor(33, 34, 40));
        p.fillRect(uvRect(0.0, 0.0, 1.0, 1.0), QColor(42, 44, 52));
    }
    backdrop_.over = QImage(pixels, QImage::Format_ARGB32_Premultiplied);
    backdrop_.over.setDevicePixelRatio(dpr);
    backdrop_.over.fill(Qt::transparent);
    QPainter p(&backdrop_.over);
    p.setRenderHint(QPainter::Antialiasing);
    // Grid.
    const QRectF sphereRect = uvRect(0.0, 0.0, 1.0, 1.0);
    if (snap_ && kGridV * scale_ >= 6.0) {
        p.setPen(QPen(QColor(255, 255, 255, 14), 1.0));
        for (int i = 0; i <= 64; ++i) {
            const double x = toWidget({i * kGridU, 0.0}).x();
            p.drawLine(QPointF(x, sphereRect.top()), QPointF(x, sphereRect.bottom()));
        }
        for (int j = 0; j <= 32; ++j) {
            const double y = toWidget({0.0, j * kGridV}).y();
            p.drawLine(QPointF(sphereRect.left(), y), QPointF(sphereRect.right(), y));
        }
    }
    for (int i = -8; i <= 16; ++i) {   // every 45 degrees of longitude
        const double u = i / 8.0;
        const bool major = i % 4 == 0 || i % 4 == 2;
        p.setPen(QPen(QColor(255, 255, 255, i == 4 ? 70 : major ? 40 : 20), 1.0));
        const double x = toWidget({u, 0.0}).x();
        p.drawLine(QPointF(x, sphereRect.top()), QPointF(x, sphereRect.bottom()));
    }
    for (int j = 0; j <= 8; ++j) {   // every 22.5 degrees of latitude
        p.setPen(QPen(QColor(255, 255, 255, j == 4 ? 70 : j % 2 == 0 ? 36 : 18), 1.0));
        const double y = toWidget({0.0, j / 8.0}).y();
        p.drawLine(QPointF(toWidget({-1.0, 0.0}).x(), y), QPointF(toWidget({2.0, 0.0}).x(), y));
    }
    p.setPen(QPen(QColor(255, 255, 255, 110), 1.0));
    p.drawRect(sphereRect);

    // Labels.
    QFont f = font();
    f.setPointSizeF(std::max(7.0, f.pointSizeF() * 0.9));
    p.setFont(f);
    p.setPen(QColor(200, 205, 215, 170));
    const struct {
        double u;
        const char* text;
    } longitudes[] = {{0.0, "back  −Z"}, {0.25, "right  −X"}, {0.5, "front  +Z"}, {0.75, "left  +X"}, {1.0, "back  −Z"}};
    for (const auto& l : longitudes) {
        const QPointF at = toWidget({l.u, 1.0});
        p.drawText(QRectF(at.x() - 60, at.y() - 18, 120, 16), Qt::AlignCenter, QString::fromUtf8(l.text));
    }
    {
        const QPointF top = toWidget({0.0, 1.0});
        const QPointF bottom = toWidget({0.0, 0.0});
        p.drawText(QRectF(top.x() + 4, top.y() + 2, 120, 16), Qt::AlignLeft | Qt::AlignTop, tr("top  +Y"));
        p.drawText(QRectF(bottom.x() + 4, bottom.y() - 18, 120, 16), Qt::AlignLeft | Qt::AlignBottom, tr("bottom  −Y"));
        p.drawText(QRectF(toWidget({-1.0, 1.0}).x() + 4, top.y() + 2, 200, 16), Qt::AlignLeft | Qt::AlignTop,
                   tr("wrapped copy"));
        p.drawText(QRectF(toWidget({1.0, 1.0}).x() + 4, top.y() + 2, 200, 16), Qt::AlignLeft | Qt::AlignTop,
                   tr("wrapped copy"));
    }

}

void UvCanvas::paintEvent(QPaintEvent*) {
    if (!framed_) frameAll();
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    // The texture space's backdrop and, over the masks, its grid and labels: drawn once
    // per view (size, zoom, pan, snap), not per frame (a drag step repaints the canvas).
    updateBackdrop();
    p.drawImage(QPointF(0.0, 0.0), backdrop_.under);

    const std::vector<LayerView> views = layers();
    const QString edited = layerId();

    // Masks underneath, in the layers' colours (wrapped copies included).
    for (const LayerView& lv : views) {
        const Shape& shape = lv.spec ? lv.spec->shape : lv.drawn;
        const double softness = lv.spec ? lv.spec->softness : 0.0;
        const MaskCache& mask = maskImage(lv.id, shape, softness, lv.colour);
        if (mask.rows == 0) continue;
        const double v0 = static_cast<double>(mask.rowBegin) / DocumentSession::kCanvasMaskHeight;
        const double v1 = v0 + static_cast<double>(mask.rows) / DocumentSession::kCanvasMaskHeight;
        for (int k = -1; k <= 1; ++k) p.drawImage(uvRect(k, v0, k + 1.0, v1), mask.image);
    }

    p.drawImage(QPointF(0.0, 0.0), backdrop_.over);

    const double tol = std::max(1e-5, 0.35 / (2.0 * scale_));
    // Each outline flattened once, its wrapped copies offset from it; a copy that is off
    // the widget is not stroked (stroking antialiased and dashed paths is most of this
    // paint's cost on a CPU raster, and it runs on every drag step).
    const QRectF visible = QRectF(rect()).adjusted(-4.0, -4.0, 4.0, 4.0);
    const auto flattened = [&](const Outline& o) {
        Shape one;
        one.outlines.push_back(o);
        return flattenShape(one, tol);
    };
    const auto strokeCopies = [&](const std::vector<Polygon>& polys, double du0, const auto& penFor) {
        for (int k = -1; k <= 1; ++k) {
            QPainterPath path;
            for (const Polygon& poly : polys) {
                if (poly.empty()) continue;
                path.moveTo(toWidget(poly.front() + glm::dvec2(du0 + k, 0.0)));
                for (std::size_t i = 1; i < poly.size(); ++i) path.lineTo(toWidget(poly[i] + glm::dvec2(du0 + k, 0.0)));
                path.closeSubpath();
            }
            if (!path.controlPointRect().intersects(visible)) continue;
            p.setPen(penFor(k));
            p.drawPath(path);
        }
    };
    p.setBrush(Qt::NoBrush);

    // The shifted outlines: where each highlight is for the current camera and light.
    for (const LayerView& lv : views) {
        if (!lv.spec || !lv.offset) continue;
        const Shape shifted = displaceShape(lv.spec->shape, {lv.offset->du, lv.offset->dv});
        // After the layer's operations (docs/operations.md): each point of the outline
        // taken through their forward maps, long edges cut first so that they bend.
        const std::vector<ResolvedOp> ops = resolveOps(*lv.spec, *lv.offset);
        const auto moved = [&](std::vector<Polygon> polys) {
            if (ops.empty()) return polys;
            for (Polygon& poly : polys) {
                Polygon dense;
                for (std::size_t i = 0; i < poly.size(); ++i) {
                    const glm::dvec2 a = poly[i], b = poly[(i + 1) % poly.size()];
                    const int steps = std::clamp(static_cast<int>(glm::length(b - a) / 0.004), 1, 256);
                    for (int k = 0; k < steps; ++k) dense.push_back(forwardPoint(ops, a + (b - a) * (k / double(steps))));
                }
                poly = std::move(dense);
            }
            return polys;
        };
        QColor c = lv.colour.lighter(140);
        c.setAlpha(lv.id == edited ? 230 : 140);
        // Pens at most one pixel wide take the raster engine's fast (cosmetic) stroker, about
        // ten times cheaper than a wider antialiased or dashed stroke.
        const QPen pen(c, 1.0, Qt::DashLine);
        for (const Outline& o : shifted.outlines)   // the copy nearest [0, 1) in the middle
            strokeCopies(moved(flattened(o)), -std::floor(lv.offset->du), [&](int) { return pen; });
    }

    // Drawn outlines: the other layers thin, the edited one with its points.
    for (const LayerView& lv : views) {
        const bool isEdited = lv.id == edited;
        const auto penFor = [&](int k) {
            QColor c = lv.colour;
            c.setAlpha(k == 0 ? (isEdited ? 255 : 150) : (isEdited ? 90 : 50));
            return QPen(c, isEdited && k == 0 ? 2.0 : 1.0);
        };
        for (const Outline& o : lv.drawn.outlines) strokeCopies(flattened(o), 0.0, penFor);
    }
    if (!edited.isEmpty()) {
        const Shape shape = layerShape();
        QColor col = views.empty() ? QColor(255, 160, 60) : QColor(255, 160, 60);
        for (const LayerView& lv : views)
            if (lv.id == edited) col = lv.colour;
        for (std::size_t o = 0; o < shape.outlines.size(); ++o)
            for (std::size_t i = 0; i < shape.outlines[o].points.size(); ++i) {
                const ControlPoint& cp = shape.outlines[o].points[i];
                const QPointF at = toWidget(cp.uv);
                const bool sel = selection_.contains({static_cast<int>(o), static_cast<int>(i)});
                // An animated point has a ring in the inspector's key colours: green animated,
                // yellow keyed at this frame, orange changed and not keyed.
                const QString state = pointKeyState({static_cast<int>(o), static_cast<int>(i)});
                if (state == QLatin1String("animated") || state == QLatin1String("keyed") ||
                    state == QLatin1String("changed")) {
                    const QColor ring = state == QLatin1String("changed") ? QColor(0xff, 0x8c, 0x3a)
                                        : state == QLatin1String("keyed") ? QColor(0xf2, 0xd1, 0x4b)
                                                                          : QColor(0x6f, 0xd0, 0x8c);
                    p.setBrush(Qt::NoBrush);
                    p.setPen(QPen(ring, 2.0));
                    p.drawEllipse(at, kPointRadius + 4.0, kPointRadius + 4.0);
                }
                p.setPen(QPen(sel ? QColor(255, 255, 255) : col.darker(160), 1.2));
                p.setBrush(sel ? QColor(255, 236, 140) : col);
                const double r = sel ? kPointRadius + 1.0 : kPointRadius;
                if (cp.smooth) p.drawEllipse(at, r, r);
                else p.drawRect(QRectF(at.x() - r, at.y() - r, 2 * r, 2 * r));
                if (cp.weight != 1.0) {
                    p.setPen(QColor(230, 230, 240));
                    p.drawText(at + QPointF(r + 3, -r - 2), QStringLiteral("w %1").arg(cp.weight, 0, 'g', 3));
                }
            }
    }

    // The current operation's gizmo, over the outlines.
    if (const auto g = gizmo()) {
        std::optional<glm::dvec2> shift;
        for (const LayerView& lv : views)
            if (lv.id == edited && lv.offset) shift = glm::dvec2(lv.offset->du, lv.offset->dv);
        paintGizmo(p, *g, shift);
    }

    // The outline being drawn.
    if (tool_ == Tool::Draw && !drawing_.empty()) {
        p.setPen(QPen(QColor(255, 236, 140), 1.5));
        p.setBrush(Qt::NoBrush);
        for (std::size_t i = 1; i < drawing_.size(); ++i) p.drawLine(toWidget(drawing_[i - 1]), toWidget(drawing_[i]));
        p.setPen(QPen(QColor(255, 236, 140, 150), 1.0, Qt::DashLine));
        p.drawLine(toWidget(drawing_.back()), toWidget(snapped(toUv(mouse_))));
        for (std::size_t i = 0; i < drawing_.size(); ++i) {
            const QPointF at = toWidget(drawing_[i]);
            const bool closing = i == 0 && drawing_.size() >= 3 && pointDistance(mouse_, at) <= kPickRadius;
            p.setPen(QPen(Qt::white, 1.0));
            p.setBrush(closing ? QColor(120, 255, 160) : QColor(255, 236, 140));
            p.drawRect(QRectF(at.x() - kPointRadius, at.y() - kPointRadius, 2 * kPointRadius, 2 * kPointRadius));
        }
    }

    if (drag_ == Drag::Box) {
        p.setPen(QPen(QColor(140, 190, 255), 1.0, Qt::DashLine));
        p.setBrush(QColor(140, 190, 255, 40));
        p.drawRect(QRectF(pressPos_, mouse_).normalized());
    }

    // Read-out: the edited layer and where it is now.
    QString hud = edited.isEmpty() ? tr("No highlight layer: press P and click to draw one")
                                   : tr("Layer %1").arg(edited);
    for (const LayerView& lv : views)
        if (lv.id == edited && lv.offset)
            hud += QStringLiteral("   du %1  dv %2").arg(lv.offset->du, 0, 'f', 3).arg(lv.offset->dv, 0, 'f', 3);
    hud += tool_ == Tool::Draw ? tr("   [draw]") : QString();
    if (modal_ != Modal::None)
        hud += modal_ == Modal::Grab ? tr("   [move]") : modal_ == Modal::Rotate ? tr("   [rotate]") : tr("   [scale]");
    p.setPen(QColor(220, 222, 230));
    p.drawText(QRectF(8, height() - 22, width() - 16, 18), Qt::AlignLeft | Qt::AlignVCenter, hud);
}

// ---------------------------------------------------------------------------------------
// UvCanvasPanel

UvCanvasPanel::UvCanvasPanel(DocumentSession* session, QWidget* parent)
    : QWidget(parent), session_(session), canvas_(new UvCanvas(session, this)), toolBar_(new QToolBar(this)) {
    setObjectName(QStringLiteral("uvCanvasPanel"));
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(0);
    auto* layerBar = new QToolBar(this);
    layerBar->setIconSize(QSize(16, 16));
    layout->addWidget(toolBar_);
    layout->addWidget(layerBar);
    layout->addWidget(canvas_, 1);
    toolBar_->setIconSize(QSize(16, 16));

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
    layerBar->addSeparator();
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
    }
    if (!sel.empty()) {
        const Shape s = canvas_->layerShape();
        const auto [o, i] = *sel.begin();
        weightBox_->setValue(s.outlines[static_cast<std::size_t>(o)].points[static_cast<std::size_t>(i)].weight);
    }
    updating_ = false;
}

}  // namespace glint::ui
