#pragma once
// Helpers shared by the node editor, timeline and curve editor GUI tests: synthetic
// mouse events sent straight to a widget, documents, and an in-process bake.

#include <QApplication>
#include <QMouseEvent>
#include <QTest>
#include <QWidget>

#include "glint/bake/baker.hpp"
#include "glint/graph/document.hpp"
#include "glint/shape/shape.hpp"
#include "glint/ui/document/document_session.hpp"

namespace glint::test {

// Sends one mouse event to `w` at `pos` (widget coordinates).
inline void sendMouse(QWidget* w, QEvent::Type type, QPoint pos, Qt::MouseButton button, Qt::MouseButtons buttons,
                      Qt::KeyboardModifiers mods = Qt::NoModifier) {
    QMouseEvent e(type, QPointF(pos), QPointF(w->mapToGlobal(pos)), button, buttons, mods);
    QApplication::sendEvent(w, &e);
}

// Press at `from`, move in a few steps to `to`, release there (left button).
inline void drag(QWidget* w, QPoint from, QPoint to, Qt::KeyboardModifiers mods = Qt::NoModifier, int steps = 6) {
    sendMouse(w, QEvent::MouseButtonPress, from, Qt::LeftButton, Qt::LeftButton, mods);
    for (int i = 1; i <= steps; ++i) {
        const QPoint p = from + (to - from) * i / steps;
        sendMouse(w, QEvent::MouseMove, p, Qt::NoButton, Qt::LeftButton, mods);
    }
    sendMouse(w, QEvent::MouseButtonRelease, to, Qt::LeftButton, Qt::NoButton, mods);
}

inline void click(QWidget* w, QPoint pos, Qt::KeyboardModifiers mods = Qt::NoModifier) {
    sendMouse(w, QEvent::MouseButtonPress, pos, Qt::LeftButton, Qt::LeftButton, mods);
    sendMouse(w, QEvent::MouseButtonRelease, pos, Qt::LeftButton, Qt::NoButton, mods);
}

inline Shape rectShape(double u0, double v0, double u1, double v1) {
    Shape s;
    s.outlines.push_back(Outline{{ControlPoint{{u0, v0}}, ControlPoint{{u1, v0}}, ControlPoint{{u1, v1}},
                                  ControlPoint{{u0, v1}}}});
    return s;
}

// highlight "ring" -> guide_sphere "sphere" (centre set) -> toon_shading "shade", plus an
// unconnected highlight "rim" with another shape; positions set.
inline Document twoLayerDocument() {
    Document d;
    d.addNode("ring", "highlight", glm::dvec2(0.0, 0.0));
    d.addNode("rim", "highlight", glm::dvec2(0.0, 160.0));
    d.addNode("sphere", "guide_sphere", glm::dvec2(260.0, 40.0));
    d.addNode("shade", "toon_shading", glm::dvec2(520.0, 40.0));
    d.setParam("ring", "shape", rectShape(0.40, 0.55, 0.60, 0.65));
    d.setParam("ring", "alpha_view", 1.0);
    d.setParam("ring", "beta_view", 1.0);
    d.setParam("rim", "shape", rectShape(0.45, 0.40, 0.56, 0.48));
    d.setParam("rim", "color", glm::dvec3(0.3, 0.6, 1.0));
    d.setParam("sphere", "center", glm::dvec3(0.0, 0.0, 0.0));
    d.connect({"ring", "layer", "sphere", "layers"});
    d.connect({"sphere", "cubemap", "shade", "environment"});
    return d;
}

// The session's document evaluated now and baked at `size` on one thread.
inline std::vector<float> bakeNow(const ui::DocumentSession& s, int size = 32) {
    const Evaluated ev = s.evaluateNow();
    Baker baker(BakeOptions{1, 0});
    return baker.bakeCube(ev.sphere, ev.scene, size).rgba;
}

}  // namespace glint::test
