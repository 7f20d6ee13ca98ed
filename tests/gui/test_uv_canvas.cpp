// UV canvas: drawing outlines with clicks, dragging, inserting and deleting points,
// selections and transforms, undo and redo to exact states.
#include <QtTest>

#include "glint/graph/document.hpp"
#include "glint/ui/document_session.hpp"
#include "glint/ui/uv_canvas.hpp"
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
};

GLINT_GUI_TEST_MAIN(UvCanvasTest)
#include "test_uv_canvas.moc"
