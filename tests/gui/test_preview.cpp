// 3D preview: renders the sample through core/render, changing α_v in the inspector
// changes the picture (and undo brings the same picture back), the debug views render,
// the read-out shows du and dv, and dragging the guide sphere's centre O moves it.
#include <QDoubleSpinBox>
#include <QtTest>

#include "glint/ui/document/document_session.hpp"
#include "glint/ui/inspector/inspector.hpp"
#include "glint/ui/preview/preview_widget.hpp"
#include "glint/ui/canvas/uv_canvas.hpp"
#include "gui_test_support.hpp"

namespace {

using glint::test::differingPixels;

int distinctColours(const QImage& img) {
    QSet<QRgb> colours;
    for (int y = 0; y < img.height(); y += 4)
        for (int x = 0; x < img.width(); x += 4) colours.insert(img.pixel(x, y));
    return static_cast<int>(colours.size());
}

}  // namespace

class PreviewTest : public QObject {
    Q_OBJECT

    std::unique_ptr<glint::ui::MainWindow> window_;
    glint::ui::PreviewWidget* preview() { return window_->preview(); }

private slots:
    void init() {
        window_ = glint::test::makeWindow();
        window_->resize(900, 600);
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        QVERIFY(window_->loadSample());
        preview()->settings().cubeSize = 128;
        preview()->settings().samples = 1;
        QTRY_VERIFY(preview()->hasRenderer() || !preview()->rendererError().isEmpty());
        QVERIFY2(preview()->hasRenderer(), qPrintable(preview()->rendererError()));
        window_->session()->setCurrentNode(QStringLiteral("ring"));
        auto o = preview()->orbit();
        o.azimuth = 40.0;   // off the front: du = alpha_v * theta(e) / 2pi is not 0
        preview()->setOrbit(o);
    }
    void cleanup() { window_.reset(); }

    void alphaViewChangesThePreview() {
        const QImage before = preview()->grabFramebuffer();
        QVERIFY(!before.isNull());
        QVERIFY(distinctColours(before) > 20);
        QVERIFY(preview()->readout().contains(QStringLiteral("du")));
        QVERIFY2(preview()->readout().contains(QStringLiteral("ring  du  0.11")), qPrintable(preview()->readout()));   // ~40 / 360

        window_->inspector()->findChild<QDoubleSpinBox*>(QStringLiteral("spin_ring.alpha_view"))->setValue(0.0);
        const QImage after = preview()->grabFramebuffer();
        QVERIFY(preview()->readout().contains(QStringLiteral("ring  du  0.0000")));
        const int changed = differingPixels(before, after);
        QVERIFY2(changed > 200, qPrintable(QStringLiteral("%1 pixels changed").arg(changed)));

        window_->session()->undoStack()->undo();
        const QImage again = preview()->grabFramebuffer();
        QCOMPARE(differingPixels(before, again), 0);
    }

    void highlightFollowsTheView() {
        preview()->settings().view = glint::render::DebugView::HighlightOnly;
        const QImage a = preview()->grabFramebuffer();
        auto o = preview()->orbit();
        o.azimuth = -30.0;
        preview()->setOrbit(o);
        const QImage b = preview()->grabFramebuffer();
        QVERIFY(differingPixels(a, b) > 200);
        // With "follows view" off the scene camera drives du: the readout says 0 (front).
        preview()->setFollowsView(false);
        preview()->grabFramebuffer();
        QVERIFY(preview()->readout().contains(QStringLiteral("ring  du  0.0000")));
    }

    void debugViewsRender() {
        for (const auto lookup : {glint::render::HighlightLookup::CubeMap, glint::render::HighlightLookup::Direct})
            for (const glint::render::DebugView v : glint::render::allDebugViews()) {
                preview()->settings().lookup = lookup;
                preview()->settings().view = v;
                const QImage img = preview()->grabFramebuffer();
                QVERIFY2(distinctColours(img) > 3, glint::render::debugViewName(v).data());
            }
    }

    void draggingTheCentreMovesO() {
        preview()->grabFramebuffer();
        const auto o = preview()->originOnScreen();
        QVERIFY(o.has_value());
        const glm::dvec3 start = window_->session()->evalContext().defaultOrigin.value();
        QVERIFY(!window_->session()->document().param("sphere", "center").has_value());
        const int index = window_->session()->undoStack()->index();
        const QPoint p = o->toPoint();
        QTest::mousePress(preview(), Qt::LeftButton, {}, p);
        QTest::mouseMove(preview(), p + QPoint(10, 0));
        QTest::mouseMove(preview(), p + QPoint(30, -20));
        QTest::mouseRelease(preview(), Qt::LeftButton, {}, p + QPoint(30, -20));
        const auto centre = window_->session()->document().param("sphere", "center");
        QVERIFY(centre.has_value());
        const glm::dvec3 c = std::get<glm::dvec3>(*centre);
        QVERIFY(c != start);
        QVERIFY(c.y > start.y);   // dragged up
        QCOMPARE(window_->session()->undoStack()->index(), index + 1);
        window_->session()->undoStack()->undo();
        QVERIFY(!window_->session()->document().param("sphere", "center").has_value());
    }

    // Issue 14: a step of a point drag evaluates the document once for the canvas and the
    // preview, rasterizes the moved layer's mask once for both (the preview's draft frame
    // samples the canvas's masks), says so in the status bar, and refines when the drag
    // settles to the frame an undragged preview draws.
    void aDragDrawsADraftFromTheCanvasMasksAndRefines() {
        auto* session = window_->session();
        auto* canvas = window_->uvCanvas();
        preview()->settings().view = glint::render::DebugView::HighlightOnly;
        canvas->selectAll();
        canvas->repaint();
        preview()->grabFramebuffer();
        QVERIFY(!preview()->lastFrameWasDraft());
        QSignalSpy status(preview(), &glint::ui::PreviewWidget::statusMessage);
        const std::uint64_t drag = session->newInteraction();
        for (int step = 1; step <= 3; ++step) {
            const std::uint64_t rasterized = session->maskStore()->rasterizations();
            const std::uint64_t evaluations = session->displayedEvaluations();
            canvas->moveSelection({0.004, 0.002}, drag);
            QVERIFY(session->interactionActive());
            canvas->repaint();
            const QImage draft = preview()->grabFramebuffer();
            QVERIFY(preview()->lastFrameWasDraft());
            QVERIFY(distinctColours(draft) > 3);
            QCOMPARE(session->maskStore()->rasterizations(), rasterized + 1);
            QCOMPARE(session->displayedEvaluations(), evaluations + 1);
        }
        QCOMPARE(status.count(), 1);   // once, when the drag began
        QVERIFY2(status.front().front().toString().contains(QStringLiteral("draft while dragging")),
                 qPrintable(status.front().front().toString()));
        QVERIFY(preview()->readout().contains(QStringLiteral("draft while dragging")));
        QCOMPARE(session->undoStack()->count(), 1);   // one drag, one step

        // The mouse stops: the session settles, the preview redraws by itself, refined.
        QSignalSpy settled(session, &glint::ui::DocumentSession::interactionSettled);
        QVERIFY(settled.wait(5000));
        QVERIFY(!session->interactionActive());
        const QImage refined = preview()->grabFramebuffer();
        QVERIFY(!preview()->lastFrameWasDraft());
        QVERIFY(status.back().front().toString().contains(QStringLiteral("refined")));
        preview()->setDraftWhileDragging(false);
        QCOMPARE(differingPixels(refined, preview()->grabFramebuffer()), 0);

        // Without the draft, a drag step draws the full frame.
        preview()->setDraftWhileDragging(false);
        canvas->moveSelection({0.004, 0.0}, session->newInteraction());
        const QImage full = preview()->grabFramebuffer();
        QVERIFY(!preview()->lastFrameWasDraft());
        session->endInteraction();
        QCOMPARE(differingPixels(full, preview()->grabFramebuffer()), 0);
        // An undo ends a drag at once.
        preview()->setDraftWhileDragging(true);
        canvas->moveSelection({0.004, 0.0}, session->newInteraction());
        QVERIFY(session->interactionActive());
        session->undoStack()->undo();
        QVERIFY(!session->interactionActive());
    }

    // Issue 14: with nothing changing the preview draws no frame. (Its read-out and camera
    // badge are translucent children of the GL view; set from inside paintGL they asked
    // for another frame after every frame, for ever.) An orbit step or an edit draws one.
    void drawsNoFrameWhenNothingChanges() {
        QSignalSpy frames(preview(), &glint::ui::PreviewWidget::frameRendered);
        preview()->update();
        QVERIFY(frames.wait(10000));
        QTest::qWait(300);   // what that frame left to do
        frames.clear();
        QTest::qWait(1500);
        QCOMPARE(frames.count(), 0);
        auto o = preview()->orbit();
        o.azimuth += 5.0;
        preview()->setOrbit(o);
        QVERIFY(frames.wait(10000));
        QTest::qWait(300);
        QCOMPARE(frames.count(), 1);
        window_->inspector()->setChannelValue("ring", "alpha_view", 0.5);
        QVERIFY(frames.wait(10000));
        QTest::qWait(1500);
        QCOMPARE(frames.count(), 2);
    }

    // Panels that draw the same state share one evaluation; another state evaluates anew.
    void panelsShareOneEvaluationPerState() {
        auto* session = window_->session();
        canvas()->repaint();
        preview()->grabFramebuffer();
        const std::uint64_t n = session->displayedEvaluations();
        canvas()->repaint();
        preview()->grabFramebuffer();
        (void)session->viewShotDifference();
        QCOMPARE(session->displayedEvaluations(), n);
        const auto a = session->displayed();
        session->setCurrentFrame(session->currentFrame() + 1.0);
        QVERIFY(session->displayed() != a);
        QCOMPARE(session->displayedEvaluations(), n + 1);
        preview()->grabFramebuffer();
        QCOMPARE(session->displayedEvaluations(), n + 1);
    }

private:
    glint::ui::UvCanvas* canvas() { return window_->uvCanvas(); }
};

GLINT_GUI_TEST_MAIN(PreviewTest)
#include "test_preview.moc"
