// UV canvas: drawing outlines with clicks, dragging, inserting and deleting points,
// selections and transforms, undo and redo to exact states.
#include <QtTest>

#include <cmath>

#include "glint/graph/document.hpp"
#include "glint/graph/edit_ops.hpp"
#include "glint/graph/preset.hpp"
#include "glint/math/angles.hpp"
#include "glint/ui/document/document_session.hpp"
#include "glint/ui/canvas/uv_canvas.hpp"
#include "gui_test_support.hpp"

using glint::ControlPoint;
using glint::Document;
using glint::Shape;
using glint::ui::UvCanvas;

class UvCanvasTest : public QObject {
    Q_OBJECT

    std::unique_ptr<glint::ui::MainWindow> window_;
    UvCanvas* canvas() { return window_->uvCanvas(); }
    glint::ui::DocumentSession* session() { return window_->session(); }

    void click(const glm::dvec2& uv) { QTest::mouseClick(canvas(), Qt::LeftButton, {}, canvas()->toWidget(uv).toPoint()); }

    // A drag from `from` to `to` in a few steps.
    void drag(const QPoint& from, const QPoint& to) {
        QTest::mousePress(canvas(), Qt::LeftButton, {}, from);
        for (int i = 1; i <= 4; ++i) QTest::mouseMove(canvas(), from + (to - from) * i / 4);
        QTest::mouseRelease(canvas(), Qt::LeftButton, {}, to);
    }

    // The layer "highlight" gets a rectangle around (0.5, 0.625), the sphere a centre, and the operation `id`
    // of `type` right after it (its pivot at the rectangle's centre); the operation becomes
    // the current node.
    void addOperation(const std::string& type, const std::string& id) {
        session()->edit(QStringLiteral("Set up"), [&](Document& d) {
            Shape s;
            s.outlines.push_back({{ControlPoint{{0.4375, 0.5625}, 1.0, false}, ControlPoint{{0.5625, 0.5625}, 1.0, false},
                                   ControlPoint{{0.5625, 0.6875}, 1.0, false}, ControlPoint{{0.4375, 0.6875}, 1.0, false}}});
            d.setParam("highlight", "shape", s);
            d.setParam("sphere", "center", glm::dvec3(0.0, 1.5, 0.0));   // no mesh: the sphere needs one to evaluate
            d.addNode(id, type);
            if (!glint::insertLayerOperation(d, id, "highlight")) throw std::runtime_error("insertLayerOperation");
        });
        session()->setCurrentNode(QString::fromStdString(id));
    }
    // GLINT_GIZMO_SHOT=/tmp/gizmo: saves the canvas as /tmp/gizmo_<name>.png (to look at).
    void shot(const char* name) {
        if (qEnvironmentVariableIsSet("GLINT_GIZMO_SHOT"))
            canvas()->grab().save(qEnvironmentVariable("GLINT_GIZMO_SHOT") + QStringLiteral("_%1.png").arg(QLatin1String(name)));
    }
    // The layer "highlight" gets the rectangle of addOperation, point 3 (id 4) animated:
    // u keyed 0.4375 at frame 1 and 0.5 at frame 21; the current frame is 11.
    void animatedRectangle() {
        session()->edit(QStringLiteral("Set up"), [&](Document& d) {
            Shape s;
            s.outlines.push_back({{ControlPoint{{0.4375, 0.5625}, 1.0, false}, ControlPoint{{0.5625, 0.5625}, 1.0, false},
                                   ControlPoint{{0.5625, 0.6875}, 1.0, false}, ControlPoint{{0.4375, 0.6875}, 1.0, false}}});
            d.setParam("highlight", "shape", s);
            d.setParam("sphere", "center", glm::dvec3(0.0, 1.5, 0.0));
            d.setKey("highlight", "shape[0].points[3].u", 1.0, 0.4375);
            d.setKey("highlight", "shape[0].points[3].u", 21.0, 0.5);
        });
        session()->setCurrentNode(QStringLiteral("highlight"));
        session()->setCurrentFrame(11.0);
    }
    std::vector<std::uint32_t> pointIds() {
        std::vector<std::uint32_t> out;
        const Shape s = std::get<Shape>(*session()->document().param("highlight", "shape"));
        for (const auto& p : s.outlines[0].points) out.push_back(p.id);
        return out;
    }
    double number(const std::string& node, const std::string& channel) {
        return session()->document().channelValue(node, channel, session()->currentFrame());
    }
    // The angle (degrees) of a widget position seen from the canvas point `pivot`, in the
    // isotropic frame (2u, v).
    double isoAngle(const glm::dvec2& pivot, const QPointF& at) {
        const glm::dvec2 uv = canvas()->toUv(at);
        return std::atan2(uv.y - pivot.y, 2.0 * (uv.x - pivot.x)) * 180.0 / glint::kPi;
    }

private slots:
    void init() {
        window_ = glint::test::makeWindow();
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        window_->newDocument();   // one empty layer "highlight"
        canvas()->setSnapToGrid(true);
        canvas()->frameAll();
    }
    void cleanup() { window_.reset(); }

    void drawingByClicksCreatesThePoints() {
        canvas()->setTool(UvCanvas::Tool::Draw);
        const std::vector<glm::dvec2> pts{{0.375, 0.5}, {0.625, 0.5}, {0.625, 0.75}, {0.375, 0.75}};
        for (const auto& p : pts) click(p);
        QCOMPARE(canvas()->pendingOutline().size(), std::size_t(4));
        QVERIFY(canvas()->layerShape().outlines.empty());   // nothing in the document yet
        click(pts.front());                                   // clicking the first point closes it
        const Shape s = canvas()->layerShape();
        QCOMPARE(s.outlines.size(), std::size_t(1));
        QCOMPARE(s.outlines[0].points.size(), std::size_t(4));
        for (std::size_t i = 0; i < pts.size(); ++i) {
            QCOMPARE(s.outlines[0].points[i].uv, pts[i]);   // snapped: exact grid values
            QCOMPARE(s.outlines[0].points[i].weight, 1.0);
            QVERIFY(!s.outlines[0].points[i].smooth);
        }
        QCOMPARE(session()->undoStack()->count(), 1);
        QCOMPARE(session()->undoStack()->text(0), QStringLiteral("Draw outline"));

        // A second outline, closed with Enter.
        for (const auto& p : std::vector<glm::dvec2>{{0.125, 0.25}, {0.25, 0.25}, {0.1875, 0.375}}) click(p);
        QTest::keyClick(canvas(), Qt::Key_Return);
        QCOMPARE(canvas()->layerShape().outlines.size(), std::size_t(2));
        QCOMPARE(canvas()->layerShape().outlines[1].points[2].uv, glm::dvec2(0.1875, 0.375));

        // Escape drops an unfinished outline.
        click({0.8, 0.8});
        QTest::keyClick(canvas(), Qt::Key_Escape);
        QVERIFY(canvas()->pendingOutline().empty());
        QCOMPARE(canvas()->layerShape().outlines.size(), std::size_t(2));
    }

    void dragMovesPointsInOneUndoStep() {
        canvas()->setTool(UvCanvas::Tool::Draw);
        for (const auto& p : std::vector<glm::dvec2>{{0.375, 0.5}, {0.625, 0.5}, {0.5, 0.75}}) click(p);
        QTest::keyClick(canvas(), Qt::Key_Return);
        canvas()->setTool(UvCanvas::Tool::Select);
        canvas()->clearSelection();   // closing an outline selects it; drag one point only
        const Document before = session()->document();
        const int steps = session()->undoStack()->count();

        const QPoint from = canvas()->toWidget({0.625, 0.5}).toPoint();
        QTest::mousePress(canvas(), Qt::LeftButton, {}, from);
        for (int i = 1; i <= 5; ++i) QTest::mouseMove(canvas(), canvas()->toWidget({0.625 + 0.025 * i, 0.5 + 0.0125 * i}).toPoint());
        const QPoint to = canvas()->toWidget({0.75, 0.5625}).toPoint();
        QTest::mouseMove(canvas(), to);
        QTest::mouseRelease(canvas(), Qt::LeftButton, {}, to);

        const Shape moved = canvas()->layerShape();
        QCOMPARE(moved.outlines[0].points[1].uv, glm::dvec2(0.75, 0.5625));
        QCOMPARE(moved.outlines[0].points[0].uv, glm::dvec2(0.375, 0.5));   // the others stay
        QCOMPARE(session()->undoStack()->count(), steps + 1);             // the drag is one step
        const Document after = session()->document();

        session()->undoStack()->undo();
        QVERIFY(session()->document() == before);
        session()->undoStack()->redo();
        QVERIFY(session()->document() == after);
    }

    void insertDeleteAndSelection() {
        canvas()->setTool(UvCanvas::Tool::Draw);
        for (const auto& p : std::vector<glm::dvec2>{{0.25, 0.25}, {0.5, 0.25}, {0.5, 0.5}, {0.25, 0.5}}) click(p);
        QTest::keyClick(canvas(), Qt::Key_Return);
        canvas()->setTool(UvCanvas::Tool::Select);
        const Document drawn = session()->document();

        // Double click on the bottom edge inserts a point there.
        QTest::mouseDClick(canvas(), Qt::LeftButton, {}, canvas()->toWidget({0.375, 0.25}).toPoint());
        Shape s = canvas()->layerShape();
        QCOMPARE(s.outlines[0].points.size(), std::size_t(5));
        QCOMPARE(s.outlines[0].points[1].uv, glm::dvec2(0.375, 0.25));
        QVERIFY(canvas()->selection() == (std::set<UvCanvas::PointRef>{{0, 1}}));

        // Box selection of the two top points, Shift adds one more.
        QTest::mouseClick(canvas(), Qt::LeftButton, {}, canvas()->toWidget({0.9, 0.9}).toPoint());   // empty: clears
        QVERIFY(canvas()->selection().empty());
        const QPoint a = canvas()->toWidget({0.2, 0.6}).toPoint(), b = canvas()->toWidget({0.55, 0.45}).toPoint();
        QTest::mousePress(canvas(), Qt::LeftButton, {}, a);
        QTest::mouseMove(canvas(), (a + b) / 2);
        QTest::mouseMove(canvas(), b);
        QTest::mouseRelease(canvas(), Qt::LeftButton, {}, b);
        QVERIFY(canvas()->selection() == (std::set<UvCanvas::PointRef>{{0, 3}, {0, 4}}));
        QTest::mouseClick(canvas(), Qt::LeftButton, Qt::ShiftModifier, canvas()->toWidget({0.25, 0.25}).toPoint());
        QVERIFY(canvas()->selection() == (std::set<UvCanvas::PointRef>{{0, 0}, {0, 3}, {0, 4}}));

        // Corner/smooth and weights act on the selection.
        QTest::keyClick(canvas(), Qt::Key_C);
        s = canvas()->layerShape();
        QVERIFY(s.outlines[0].points[0].smooth && s.outlines[0].points[3].smooth && !s.outlines[0].points[1].smooth);
        canvas()->setSelectionWeight(0.5);
        QCOMPARE(canvas()->layerShape().outlines[0].points[4].weight, 0.5);
        QCOMPARE(canvas()->layerShape().outlines[0].points[2].weight, 1.0);

        // Delete removes them; an outline left with < 3 points would go entirely.
        QTest::keyClick(canvas(), Qt::Key_Delete);
        // 5 - 3 = 2 points: below the minimum, so the outline is gone.
        QVERIFY(canvas()->layerShape().outlines.empty());
        // Undo everything back to the drawn outline, exactly.
        while (session()->undoStack()->text(session()->undoStack()->index() - 1) != QStringLiteral("Draw outline"))
            session()->undoStack()->undo();
        QVERIFY(session()->document() == drawn);
    }

    void rotateAndScaleTheSelection() {
        canvas()->setTool(UvCanvas::Tool::Draw);
        for (const auto& p : std::vector<glm::dvec2>{{0.375, 0.5}, {0.625, 0.5}, {0.625, 0.625}, {0.375, 0.625}}) click(p);
        QTest::keyClick(canvas(), Qt::Key_Return);
        canvas()->selectAll();
        const Document start = session()->document();
        canvas()->scaleSelection(2.0);
        Shape s = canvas()->layerShape();
        QCOMPARE(s.outlines[0].points[0].uv, glm::dvec2(0.25, 0.4375));
        QCOMPARE(s.outlines[0].points[2].uv, glm::dvec2(0.75, 0.6875));
        canvas()->rotateSelection(180.0);
        s = canvas()->layerShape();
        QVERIFY(std::abs(s.outlines[0].points[0].uv.x - 0.75) < 1e-12 && std::abs(s.outlines[0].points[0].uv.y - 0.6875) < 1e-12);
        canvas()->moveSelection({0.125, 0.0});
        QVERIFY(std::abs(canvas()->layerShape().outlines[0].points[0].uv.x - 0.875) < 1e-12);
        session()->undoStack()->undo();
        session()->undoStack()->undo();
        session()->undoStack()->undo();
        QVERIFY(session()->document() == start);

        // Modal grab with the keyboard: G, move, Esc leaves no undo step.
        const int steps = session()->undoStack()->index();
        QTest::mouseMove(canvas(), canvas()->toWidget({0.5, 0.5}).toPoint());
        QTest::keyClick(canvas(), Qt::Key_G);
        QTest::mouseMove(canvas(), canvas()->toWidget({0.6, 0.55}).toPoint());
        QVERIFY(!(session()->document() == start));
        QTest::keyClick(canvas(), Qt::Key_Escape);
        QVERIFY(session()->document() == start);
        QCOMPARE(session()->undoStack()->index(), steps);
        QCOMPARE(session()->undoStack()->count(), steps);   // the cancelled move left no step
    }

    void rotateGizmoDragsThePivotAndTheAngle() {
        canvas()->setSnapToGrid(false);
        addOperation("rotate", "turn");
        QCOMPARE(canvas()->layerId(), QStringLiteral("highlight"));   // the chain's highlight is edited
        const glm::dvec2 pivot0{number("turn", "pivot_u"), number("turn", "pivot_v")};
        QVERIFY(std::abs(pivot0.x - 0.5) < 1e-12 && std::abs(pivot0.y - 0.625) < 1e-12);
        const auto pivotAt = canvas()->gizmoPivotPos();
        QVERIFY(pivotAt.has_value());
        QVERIFY(QLineF(*pivotAt, canvas()->toWidget(pivot0)).length() < 1e-9);
        const auto knobAt = canvas()->gizmoAnglePos();   // angle 0: along +u
        QVERIFY(knobAt.has_value());
        QVERIFY(QLineF(*knobAt, *pivotAt + QPointF(UvCanvas::kGizmoArm, 0.0)).length() < 1e-9);
        const Shape drawn = canvas()->layerShape();
        const Document before = session()->document();
        const int steps = session()->undoStack()->count();

        // The pivot handle: moved by the drag, one undo step.
        const QPoint from = pivotAt->toPoint(), to = from + QPoint(30, -20);
        drag(from, to);
        const glm::dvec2 onePixel = canvas()->toUv(QPointF(1.0, 1.0)) - canvas()->toUv(QPointF(0.0, 0.0));
        const glm::dvec2 moved{number("turn", "pivot_u"), number("turn", "pivot_v")};
        const glm::dvec2 expected = pivot0 + glm::dvec2(30.0 * onePixel.x, 20.0 * -onePixel.y);
        QVERIFY2(std::abs(moved.x - expected.x) <= std::abs(onePixel.x) && std::abs(moved.y - expected.y) <= std::abs(onePixel.y),
                 qPrintable(QStringLiteral("pivot %1 %2, expected %3 %4").arg(moved.x).arg(moved.y).arg(expected.x).arg(expected.y)));
        QCOMPARE(session()->undoStack()->count(), steps + 1);
        QCOMPARE(session()->undoStack()->text(steps), QStringLiteral("Move pivot"));
        QVERIFY(QLineF(*canvas()->gizmoPivotPos(), canvas()->toWidget(moved)).length() < 1e-9);
        QVERIFY(canvas()->layerShape() == drawn);   // the shape is not edited
        session()->undoStack()->undo();
        QVERIFY(session()->document() == before);
        session()->undoStack()->redo();
        QCOMPARE(number("turn", "pivot_u"), moved.x);

        // The angle knob: the angle of the drag's end about the pivot, in (2u, v).
        const QPointF c = *canvas()->gizmoPivotPos();
        const QPoint press = canvas()->gizmoAnglePos()->toPoint();
        const QPoint target = (c + QPointF(40.0, -50.0)).toPoint();
        const Document beforeTurn = session()->document();
        drag(press, target);
        const double turned = number("turn", "angle");
        const double exact = isoAngle(moved, target) - isoAngle(moved, press);   // turned as much as the mouse
        QVERIFY2(std::abs(turned - exact) < 1e-6, qPrintable(QStringLiteral("angle %1, expected %2").arg(turned).arg(exact)));
        QVERIFY(std::abs(turned - isoAngle(moved, target)) < 1.0);                  // ~51 degrees
        QVERIFY(turned > 45.0 && turned < 57.0);
        QCOMPARE(session()->undoStack()->count(), steps + 2);
        QCOMPARE(session()->undoStack()->text(steps + 1), QStringLiteral("Set angle"));
        // The knob follows, and the evaluated layer turns by it (what the dashed outline shows).
        const QPointF knob = *canvas()->gizmoAnglePos() - c;
        QVERIFY(std::abs(std::atan2(-knob.y(), knob.x()) * 180.0 / glint::kPi - turned) < 1e-9);
        const auto ev = session()->displayed();
        QCOMPARE(ev->sphere.layers.size(), std::size_t(1));
        QCOMPARE(ev->sphere.layers[0].ops.size(), std::size_t(1));
        QCOMPARE(ev->sphere.layers[0].ops[0].angle, turned);
        QCOMPARE(ev->sphere.layers[0].ops[0].pivot, moved);
        session()->undoStack()->undo();
        QVERIFY(session()->document() == beforeTurn);
        session()->undoStack()->undo();
        QVERIFY(session()->document() == before);

        // Snap on: the angle goes in steps of 15 degrees.
        canvas()->setSnapToGrid(true);
        drag(canvas()->gizmoAnglePos()->toPoint(), (*canvas()->gizmoPivotPos() + QPointF(40.0, -50.0)).toPoint());
        QCOMPARE(number("turn", "angle"), 45.0);
        shot("rotate");
    }

    void gizmoOnlyForItsOperation() {
        canvas()->setSnapToGrid(false);
        addOperation("rotate", "turn");
        const QPoint pivotAt = canvas()->gizmoPivotPos()->toPoint();
        session()->setCurrentNode(QStringLiteral("highlight"));
        QVERIFY(!canvas()->gizmoPivotPos().has_value());
        QVERIFY(!canvas()->gizmoAnglePos().has_value());
        const double u0 = number("turn", "pivot_u"), v0 = number("turn", "pivot_v");
        drag(pivotAt, pivotAt + QPoint(30, -20));
        QCOMPARE(number("turn", "pivot_u"), u0);
        QCOMPARE(number("turn", "pivot_v"), v0);
        session()->setCurrentNode(QStringLiteral("shade"));   // another node type: none either
        QVERIFY(!canvas()->gizmoPivotPos().has_value());
    }

    void splitGizmoTurnsTheCut() {
        canvas()->setSnapToGrid(false);
        addOperation("split", "cut");
        session()->edit(QStringLiteral("Gap"), [](Document& d) { d.setParam("cut", "gap", 0.05); });
        const glm::dvec2 pivot{number("cut", "pivot_u"), number("cut", "pivot_v")};
        const QPointF c = *canvas()->gizmoPivotPos();
        const QPoint press = canvas()->gizmoAnglePos()->toPoint();
        const QPoint target = (c + QPointF(-20.0, -60.0)).toPoint();   // up and to the left: ~108 degrees
        drag(press, target);
        const double angle = number("cut", "angle");
        QVERIFY2(std::abs(angle - (isoAngle(pivot, target) - isoAngle(pivot, press))) < 1e-6, qPrintable(QString::number(angle)));
        QVERIFY(angle > 100.0 && angle < 115.0);
        QCOMPARE(number("cut", "gap"), 0.05);
        QCOMPARE(number("cut", "pivot_u"), pivot.x);
        shot("split");
    }

    void scaleGizmoTurnsTheAxis() {
        canvas()->setSnapToGrid(true);
        addOperation("scale", "stretch");
        session()->edit(QStringLiteral("Scale"), [](Document& d) { d.setParam("stretch", "scale", 1.6); });
        drag(canvas()->gizmoAnglePos()->toPoint(), (*canvas()->gizmoPivotPos() + QPointF(50.0, -30.0)).toPoint());
        QCOMPARE(number("stretch", "angle"), 30.0);   // ~31 degrees, snapped
        QCOMPARE(number("stretch", "scale"), 1.6);
        shot("scale");
    }

    void amountHandlesDragTheScaleAndTheGap() {
        canvas()->setSnapToGrid(false);
        addOperation("scale", "stretch");
        QVERIFY(canvas()->gizmoAmountPos().has_value());
        const QPointF c = *canvas()->gizmoPivotPos();
        // Angle 0: the axis runs along +u; the handle is on the -u end, half an arm out at
        // scale 1. Dragged to twice as far: scale 2; one undo step.
        const QPointF at = *canvas()->gizmoAmountPos();
        QVERIFY(std::abs(at.y() - c.y()) < 1e-9 && at.x() < c.x());
        const int steps = session()->undoStack()->count();
        drag(at.toPoint(), (c + 2.0 * (at - c)).toPoint());
        QVERIFY2(std::abs(number("stretch", "scale") - 2.0) < 0.05, qPrintable(QString::number(number("stretch", "scale"))));
        QCOMPARE(session()->undoStack()->count(), steps + 1);
        shot("scale_amount");

        // Split: the handle sits on the gap edge; dragging it across the cut sets the gap.
        session()->undoStack()->undo();
        session()->undoStack()->undo();   // the set-up too
        addOperation("split", "cut");
        const QPointF sc = *canvas()->gizmoPivotPos();
        const QPointF g0 = *canvas()->gizmoAmountPos();   // gap 0: on the cut line (angle 0: horizontal)
        QVERIFY(std::abs(g0.y() - sc.y()) < 1e-9);
        const QPointF to = g0 + QPointF(0.0, -20.0);   // 20 px across: gap = 2 * 20 px in v units
        drag(g0.toPoint(), to.toPoint());
        const double expected = 2.0 * std::abs(canvas()->toUv(to).y - canvas()->toUv(sc).y);
        QVERIFY2(std::abs(number("cut", "gap") - expected) < 0.01, qPrintable(QString::number(number("cut", "gap"))));
        QVERIFY(number("cut", "gap") > 0.0);
        shot("split_amount");
    }

    // Bend: a gizmo no line of the canvas names (glint/bake/operation.hpp): the handle sits
    // on the axis behind the pivot at amount 0; dragged across the axis it bends the layer,
    // by the distance over the handle's reach squared (docs/operations.md).
    void bendHandleBendsTheLayer() {
        canvas()->setSnapToGrid(false);
        addOperation("bend", "curve");
        const QPointF c = *canvas()->gizmoPivotPos();
        const QPointF h0 = *canvas()->gizmoAmountPos();
        QVERIFY(std::abs(h0.y() - c.y()) < 1e-9 && h0.x() < c.x());   // angle 0: on the -u side
        const QPointF knob = *canvas()->gizmoAnglePos();
        QVERIFY(std::hypot(knob.x() - h0.x(), knob.y() - h0.y()) > 2.0 * 7.0);   // apart from the knob
        const int steps = session()->undoStack()->count();
        const QPointF to = h0 + QPointF(0.0, -16.0);   // up on the canvas: a positive bend
        drag(h0.toPoint(), to.toPoint());
        const double reach = std::abs(canvas()->toUv(h0).x - canvas()->toUv(c).x) * 2.0;   // isotropic units
        const double expected = (canvas()->toUv(to).y - canvas()->toUv(c).y) / (reach * reach);
        QVERIFY2(std::abs(number("curve", "amount") - expected) < 0.05 * std::abs(expected),
                 qPrintable(QString::number(number("curve", "amount")) + " vs " + QString::number(expected)));
        QVERIFY(number("curve", "amount") > 0.0);
        QCOMPARE(session()->undoStack()->count(), steps + 1);
        // The handle follows: it sits where it was dropped.
        const QPointF h1 = *canvas()->gizmoAmountPos();
        QVERIFY2(std::hypot(h1.x() - to.x(), h1.y() - to.y()) < 1.5, qPrintable(QString("%1 %2").arg(h1.x()).arg(h1.y())));
        // Turning the axis keeps the amount.
        drag(canvas()->gizmoAnglePos()->toPoint(), (c + QPointF(0.0, -72.0)).toPoint());
        QVERIFY(std::abs(number("curve", "angle") - 90.0) < 2.0);
        QVERIFY(number("curve", "amount") > 0.0);
        shot("bend");
    }

    void gizmoFollowsTheInspectorsKeyRule() {
        canvas()->setSnapToGrid(true);
        addOperation("rotate", "turn");
        session()->setCurrentFrame(10.0);
        session()->edit(QStringLiteral("Key"), [](Document& d) { d.setKey("turn", "angle", 10.0, 0.0); });
        const QPoint target = (*canvas()->gizmoPivotPos() + QPointF(0.0, -60.0)).toPoint();   // straight up
        // A key at this frame: the drag moves it.
        drag(canvas()->gizmoAnglePos()->toPoint(), target);
        QCOMPARE(number("turn", "angle"), 90.0);
        QVERIFY(session()->pendingValues().empty());
        // No key at this frame: the value is pending ("changed, not keyed"), the document keeps its key.
        session()->setCurrentFrame(20.0);
        const Document keyed = session()->document();
        drag(canvas()->gizmoAnglePos()->toPoint(), (*canvas()->gizmoPivotPos() + QPointF(-60.0, 0.0)).toPoint());
        QVERIFY(session()->document() == keyed);
        const auto it = session()->pendingValues().find({"turn", "angle"});
        QVERIFY(it != session()->pendingValues().end());
        QCOMPARE(it->second, 180.0);
        QVERIFY(std::abs(canvas()->gizmoAnglePos()->x() - (canvas()->gizmoPivotPos()->x() - UvCanvas::kGizmoArm)) < 1e-6);
    }

    void layersAndCurrentNode() {
        // The canvas edits the session's current node when it is a highlight.
        std::string second;
        session()->edit(QStringLiteral("Add layer"), [&](Document& d) { second = glint::ui::addHighlightLayer(d); });
        session()->setCurrentNode(QString::fromStdString(second));
        QCOMPARE(canvas()->layerId(), QString::fromStdString(second));
        canvas()->setTool(UvCanvas::Tool::Draw);
        for (const auto& p : std::vector<glm::dvec2>{{0.125, 0.125}, {0.25, 0.125}, {0.25, 0.25}}) click(p);
        QTest::keyClick(canvas(), Qt::Key_Return);
        const Document& d = session()->document();
        QCOMPARE(std::get<Shape>(*d.param(second, "shape")).outlines.size(), std::size_t(1));
        QVERIFY(std::get<Shape>(*d.param("highlight", "shape")).outlines.empty());
        session()->setCurrentNode(QStringLiteral("shade"));   // not a highlight: the first layer
        QCOMPARE(canvas()->layerId(), QStringLiteral("highlight"));
    }

    // Issue 10, "Stable point identity": the canvas shows and edits the animated shape at
    // the current frame; curves stay on their points through inserts, undo, redo and a
    // preset round trip; an animated point can't be deleted.
    void insertBeforeAnAnimatedPointKeepsItsCurveThroughUndoRedoAndPresets() {
        animatedRectangle();
        const glint::Curve curve = *session()->document().curve("highlight", "shape#4.u");
        // Shown at frame 11: point 3 halfway along its curve, not at its static u.
        QCOMPARE(canvas()->layerShape().outlines[0].points[3].uv.x, curve.evaluate(11.0));
        QCOMPARE(canvas()->pointKeyState({0, 3}), QStringLiteral("animated"));
        QCOMPARE(canvas()->pointKeyState({0, 2}), QStringLiteral("none"));

        canvas()->insertPoint(0, 2, {0.5, 0.6875});   // between points 2 and 3
        QCOMPARE(pointIds(), (std::vector<std::uint32_t>{1, 2, 3, 5, 4}));
        QCOMPARE(*session()->document().curve("highlight", "shape#4.u"), curve);
        QCOMPARE(session()->document().canonicalChannel("highlight", "shape[0].points[4].u"), std::string("shape#4.u"));
        QCOMPARE(canvas()->layerShape().outlines[0].points[4].uv.x, curve.evaluate(11.0));
        QCOMPARE(canvas()->pointKeyState({0, 4}), QStringLiteral("animated"));
        QCOMPARE(canvas()->pointKeyState({0, 3}), QStringLiteral("none"));
        const Document inserted = session()->document();

        session()->undoStack()->undo();
        QCOMPARE(pointIds(), (std::vector<std::uint32_t>{1, 2, 3, 4}));
        QCOMPARE(canvas()->layerShape().outlines[0].points[3].uv.x, curve.evaluate(11.0));
        session()->undoStack()->redo();
        QVERIFY(session()->document() == inserted);

        const Document back = glint::presetFromJson(glint::presetToJson(session()->document()));
        QVERIFY(back == inserted);
        QCOMPARE(*back.curve("highlight", "shape#4.u"), curve);
        QCOMPARE(back.shapeAt("highlight", 11.0)->outlines[0].points[4].uv.x, curve.evaluate(11.0));
    }

    void draggingAnAnimatedPointFollowsTheKeyRule() {
        animatedRectangle();
        canvas()->setSnapToGrid(false);
        const Document start = session()->document();
        const double shown = canvas()->layerShape().outlines[0].points[3].uv.x;

        // Frame 11 has no key: the move shows, is "changed, not keyed", and the document's
        // curve and static shape are untouched.
        canvas()->setSelection({{0, 3}});
        canvas()->moveSelection({0.03, 0.0});
        QVERIFY(session()->document() == start);
        QCOMPARE(canvas()->pointKeyState({0, 3}), QStringLiteral("changed"));
        QVERIFY(std::abs(canvas()->layerShape().outlines[0].points[3].uv.x - (shown + 0.03)) < 1e-12);
        QCOMPARE(canvas()->layerShape().outlines[0].points[3].uv.y, 0.6875);
        // K keys it at this frame: a third key, the value as shown.
        QTest::keyClick(canvas(), Qt::Key_K);
        const glint::Curve* c = session()->document().curve("highlight", "shape#4.u");
        QVERIFY(c && c->size() == 3);
        QVERIFY(std::abs(c->evaluate(11.0) - (shown + 0.03)) < 1e-12);
        QCOMPARE(canvas()->pointKeyState({0, 3}), QStringLiteral("keyed"));

        // K keyed v too (a one-key curve). On a keyed frame the keys move; point 2, not
        // animated, moves in the static shape; all in one undo step.
        QVERIFY(session()->document().curve("highlight", "shape#4.v") != nullptr);
        const int steps = session()->undoStack()->count();
        canvas()->setSelection({{0, 2}, {0, 3}});
        canvas()->moveSelection({0.01, 0.0625});
        QCOMPARE(session()->undoStack()->count(), steps + 1);
        QVERIFY(std::abs(session()->document().curve("highlight", "shape#4.u")->evaluate(11.0) - (shown + 0.04)) < 1e-12);
        QCOMPARE(session()->document().curve("highlight", "shape#4.v")->evaluate(11.0), 0.75);
        const Shape stat = std::get<Shape>(*session()->document().param("highlight", "shape"));
        QCOMPARE(stat.outlines[0].points[3].uv.x, 0.4375);   // static values of #4: unchanged
        QCOMPARE(stat.outlines[0].points[3].uv.y, 0.6875);
        QCOMPARE(stat.outlines[0].points[2].uv, glm::dvec2(0.5725, 0.75));
        QCOMPARE(canvas()->pointKeyState({0, 3}), QStringLiteral("keyed"));
        canvas()->setSelection({{0, 3}});

        // A move at an unkeyed frame is dropped by a frame change, like the inspector's.
        session()->setCurrentFrame(5.0);
        canvas()->moveSelection({0.02, 0.0});
        QCOMPARE(canvas()->pointKeyState({0, 3}), QStringLiteral("changed"));
        session()->setCurrentFrame(6.0);
        QCOMPARE(canvas()->pointKeyState({0, 3}), QStringLiteral("animated"));
    }

    void deletingAnAnimatedPointIsRefusedWithTheReason() {
        animatedRectangle();
        QString status;
        connect(canvas(), &UvCanvas::statusMessage, this, [&](const QString& m) { status = m; });
        const Document start = session()->document();
        canvas()->setSelection({{0, 3}});
        QTest::keyClick(canvas(), Qt::Key_Delete);
        QVERIFY(session()->document() == start);
        QVERIFY2(status.contains(QStringLiteral("point #4 is animated ('shape#4.u')")), qPrintable(status));
        // Another point goes, and the curve stays on #4.
        canvas()->setSelection({{0, 0}});
        canvas()->insertPoint(0, 0, {0.5, 0.5625});
        canvas()->setSelection({{0, 0}});
        QTest::keyClick(canvas(), Qt::Key_Delete);
        QCOMPARE(pointIds(), (std::vector<std::uint32_t>{5, 2, 3, 4}));
        QVERIFY(session()->document().curve("highlight", "shape#4.u") != nullptr);
    }
};

GLINT_GUI_TEST_MAIN(UvCanvasTest)
#include "test_uv_canvas.moc"
