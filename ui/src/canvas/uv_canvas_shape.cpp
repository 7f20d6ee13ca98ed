// The UV canvas's shape editing: picking, the selection, the edits of the edited layer's
// shape and the modal transforms G, R, S (glint/ui/canvas/uv_canvas.hpp).
#include "glint/ui/canvas/uv_canvas.hpp"

#include <algorithm>
#include <cmath>

#include "glint/error.hpp"
#include "glint/graph/edit_ops.hpp"
#include "glint/math/angles.hpp"
#include "glint/ui/document/document_session.hpp"

#include "canvas/uv_canvas_internal.hpp"

namespace glint::ui {

using namespace canvas_detail;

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

}  // namespace glint::ui
