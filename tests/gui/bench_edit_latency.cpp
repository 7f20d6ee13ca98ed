// Edit-to-frame latency of Glint Studio (docs/PERFORMANCE.md): from an edit to the
// window's next frame (the event loop's pass that repaints every dirty panel, the
// preview's paintGL and the window's composition and flush), with four
// highlight layers and 512 x 512 cube faces, for three edits in one run: a point drag in
// the UV canvas, a slider drag in the inspector (alpha view) and a scrub of the timeline
// over an animated channel, and a Pose drag of the ring on the hair in the preview; each against the frame with nothing changed (targets: median
// <= 1.25x, p90 <= 1.5x). Run under xvfb-run (llvmpipe here).
//
//   xvfb-run -a -s "-screen 0 1600x1000x24" build/tests/gui/glint_studio_latency [ITERATIONS]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include <QThread>


#include "glint/ui/document/document_helpers.hpp"
#include "glint/ui/document/document_session.hpp"
#include "glint/ui/inspector/inspector.hpp"
#include "glint/ui/preview/preview_widget.hpp"
#include "glint/ui/canvas/uv_canvas.hpp"
#include "gui_test_support.hpp"

using Clock = std::chrono::steady_clock;

namespace {

double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

struct Stats {
    double median = 0.0, p90 = 0.0;
};

Stats report(const char* what, std::vector<double> v, double idleMedian = 0.0) {
    std::sort(v.begin(), v.end());
    const auto at = [&](double q) { return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))]; };
    std::printf("%-34s median %7.2f ms   p90 %7.2f ms   max %7.2f ms", what, at(0.5), at(0.9), v.back());
    if (idleMedian > 0.0) std::printf("   (%.2fx / %.2fx the unchanged frame)", at(0.5) / idleMedian, at(0.9) / idleMedian);
    std::printf("\n");
    return {at(0.5), at(0.9)};
}

}  // namespace

int main(int argc, char** argv) {
    glint::test::setUpGuiTestProcess();
    QApplication app(argc, argv);
    const int iterations = argc > 1 ? std::max(5, std::atoi(argv[1])) : 60;
    auto window = glint::test::makeWindow();
    window->resize(1280, 800);
    window->show();
    if (!QTest::qWaitForWindowExposed(window.get())) return 1;
    if (!window->loadSample()) return 1;
    // GLINT_BENCH_CHARACTER=FILE: the same edits on a skinned character (File ▸ Open
    // Character…), drawn deformed at every frame (docs/characters.md).
    if (qEnvironmentVariableIsSet("GLINT_BENCH_CHARACTER") && !window->openCharacter(qEnvironmentVariable("GLINT_BENCH_CHARACTER")))
        return 1;
    auto* session = window->session();
    auto* preview = window->preview();
    auto* canvas = window->uvCanvas();

    // Four layers: the ring and three copies of its shape, each following view and light
    // differently.
    const glint::Shape ring = std::get<glint::Shape>(*session->document().param("ring", "shape"));
    session->edit(QStringLiteral("layers"), [&](glint::Document& d) {
        for (int i = 1; i <= 3; ++i) {
            const std::string id = glint::ui::addHighlightLayer(d, "layer");
            glint::Shape s = ring;
            for (auto& o : s.outlines)
                for (auto& p : o.points) p.uv += glm::dvec2(0.0, -0.12 * i);
            d.setParams(id, {{"shape", s}, {"alpha_view", 0.5 * i}, {"alpha_light", 0.2}, {"beta_view", 0.7}, {"softness", 0.01}});
        }
        // An animated channel for the scrub: the last layer's alpha_light over frames 1..48.
        const std::string last = glint::ui::highlightLayers(d).back();
        d.setKey(last, "alpha_light", 1.0, 0.0);
        d.setKey(last, "alpha_light", 48.0, 1.0);
    });
    (void)preview->grabFramebuffer();   // the renderer exists and has chosen its defaults
    preview->settings().cubeSize = 512;
    // The preview's defaults for this GL (on llvmpipe: MSAA off, direct lookup), unless
    // overridden: GLINT_BENCH_SAMPLES=N (MSAA), GLINT_BENCH_SPHERE=0 (no guide sphere
    // wireframe), GLINT_BENCH_DIRECT=1 / GLINT_BENCH_CUBEMAP=1 (lookup), GLINT_BENCH_CUBE=N.
    if (qEnvironmentVariableIsSet("GLINT_BENCH_CUBEMAP")) preview->settings().lookup = glint::render::HighlightLookup::CubeMap;
    if (qEnvironmentVariableIsSet("GLINT_BENCH_SAMPLES")) preview->settings().samples = qEnvironmentVariableIntValue("GLINT_BENCH_SAMPLES");
    if (qEnvironmentVariableIsSet("GLINT_BENCH_DIRECT")) preview->settings().lookup = glint::render::HighlightLookup::Direct;
    if (qEnvironmentVariableIsSet("GLINT_BENCH_CUBE")) preview->settings().cubeSize = qEnvironmentVariableIntValue("GLINT_BENCH_CUBE");
    if (qEnvironmentVariableIsSet("GLINT_BENCH_SPHERE")) preview->settings().guideSphere = qEnvironmentVariableIntValue("GLINT_BENCH_SPHERE") != 0;
    preview->setOrbit({preview->orbit().target, 35.0, 15.0, preview->orbit().distance, 30.0});
    session->setCurrentNode(QStringLiteral("ring"));
    canvas->selectAll();

    // What the Studio does after an input event: one pass of the event loop, in which
    // every panel marked dirty repaints (the UV canvas, the inspector, ..., the preview's
    // paintGL) and the window is composed and flushed to the X server. `present()` runs
    // that pass until the preview has drawn its frame.
    int painted = 0;
    QObject::connect(preview, &glint::ui::PreviewWidget::frameRendered, [&](double) { ++painted; });
    const auto present = [&] {
        const int before = painted;
        for (int k = 0; k < 100 && painted == before; ++k) QApplication::processEvents();
        QApplication::processEvents();   // what the pass left posted (a status text)
    };
    for (int i = 0; i < 5; ++i) {   // warm up: mesh upload, shaders, masks
        preview->update();
        present();
    }
    if (!preview->hasRenderer()) {
        std::fprintf(stderr, "no renderer: %s\n", qPrintable(preview->rendererError()));
        return 1;
    }
    const int warm = std::max(5, iterations / 4);

    std::vector<double> idleMs, orbitMs;
    for (int i = 0; i < warm * 2; ++i) {   // nothing changed: the preview redrawn as it is
        const auto t0 = Clock::now();
        preview->update();
        present();
        idleMs.push_back(ms(Clock::now() - t0));
    }
    for (int i = 0; i < warm; ++i) {   // the view moves: du, dv change
        auto o = preview->orbit();
        o.azimuth += 1.0;
        const auto t0 = Clock::now();
        preview->setOrbit(o);
        present();
        orbitMs.push_back(ms(Clock::now() - t0));
    }
    // A point drag in one direction (each step a new shape, as under the mouse). While
    // the drag is in progress the preview draws its draft (docs/studio.md);
    // GLINT_BENCH_NO_DRAFT=1 measures the full frame instead.
    preview->setDraftWhileDragging(!qEnvironmentVariableIsSet("GLINT_BENCH_NO_DRAFT"));
    std::vector<double> editMs, dragMs, paintMs;
    const std::uint64_t drag = session->newInteraction();
    const std::uint64_t rasterizedBefore = session->maskStore()->rasterizations();
    const std::uint64_t evaluationsBefore = session->displayedEvaluations();
    for (int i = 0; i < iterations; ++i) {
        const auto t0 = Clock::now();
        canvas->moveSelection({0.5 / 512.0, 0.25 / 256.0 * (i % 2 == 0 ? 1.0 : -0.5)}, drag);   // one drag step
        const auto t1 = Clock::now();
        present();
        const auto t2 = Clock::now();
        editMs.push_back(ms(t1 - t0));
        dragMs.push_back(ms(t2 - t0));
        paintMs.push_back(preview->lastFrameMilliseconds());
    }
    const bool draftSeen = preview->lastFrameWasDraft();
    const double rasterizedPerStep =
        static_cast<double>(session->maskStore()->rasterizations() - rasterizedBefore) / iterations;
    const double evaluationsPerStep =
        static_cast<double>(session->displayedEvaluations() - evaluationsBefore) / iterations;
    // The drag ends (the mouse released): the refined frame, masks at full size.
    std::vector<double> refineMs;
    for (int i = 0; i < warm; ++i) {
        canvas->moveSelection({-0.5 / 512.0, 0.0}, session->newInteraction());
        present();
        const auto t0 = Clock::now();
        session->endInteraction();
        present();
        refineMs.push_back(ms(Clock::now() - t0));
    }
    std::printf("Glint Studio edit-to-frame latency: %d iterations, 4 layers, %d^2 cube faces, window %dx%d, preview %dx%d\n",
                iterations, preview->settings().cubeSize, window->width(), window->height(), preview->width(), preview->height());
    std::printf("GL: %s; %s lookup, MSAA %d, guide sphere %s, %d threads available\n", qPrintable(preview->contextDescription()),
                preview->settings().lookup == glint::render::HighlightLookup::Direct ? "direct" : "cube-map",
                preview->settings().samples, preview->settings().guideSphere ? "on" : "off", QThread::idealThreadCount());
    // A slider drag in the inspector: alpha view of the ring, one drag (one undo step).
    std::vector<double> sliderMs;
    const std::uint64_t slide = session->newInteraction();
    for (int i = 0; i < iterations; ++i) {
        const auto t0 = Clock::now();
        window->inspector()->setChannelValue("ring", "alpha_view", 1.0 - 0.002 * i, slide);
        present();
        sliderMs.push_back(ms(Clock::now() - t0));
    }
    session->endInteraction();
    present();
    // A scrub: the current frame moves over the animated channel.
    std::vector<double> scrubMs;
    for (int i = 0; i < iterations; ++i) {
        const auto t0 = Clock::now();
        session->setCurrentFrame(1.0 + static_cast<double>(i % 48));
        present();
        scrubMs.push_back(ms(Clock::now() - t0));
    }
    // A Pose drag on the hair (issue 28): the ring grabbed in the preview and dragged, each
    // step a pick of the surface under the cursor and the layer shown moved there.
    session->setCurrentFrame(1.0);
    preview->setTool(glint::ui::PreviewTool::Pose);
    present();
    QPoint grab(-1, -1);
    for (int y = 0; y < preview->height() && grab.x() < 0; y += 6)
        for (int x = 0; x < preview->width() && grab.x() < 0; x += 6)
            if (const auto pick = preview->pickAt(QPointF(x, y)); pick && pick->layer && pick->layer->name == "ring") grab = {x, y};
    std::vector<double> poseMs;
    if (grab.x() >= 0) {
        QTest::mousePress(preview, Qt::LeftButton, {}, grab);
        present();
        for (int i = 0; i < iterations; ++i) {
            const QPointF at(grab.x() + (i % 8), grab.y() + (i % 5));
            QMouseEvent move(QEvent::MouseMove, at, preview->mapToGlobal(at), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
            const auto t0 = Clock::now();
            QApplication::sendEvent(preview, &move);
            present();
            poseMs.push_back(ms(Clock::now() - t0));
        }
        QTest::mouseRelease(preview, Qt::LeftButton, {}, grab + QPoint(3, 3));
        present();
    }
    std::printf("point drag: preview draft frames %s; %.2f mask rasterizations and %.2f evaluations per step (canvas and preview together)\n",
                draftSeen ? "on" : "off", rasterizedPerStep, evaluationsPerStep);
    const Stats idle = report("frame, nothing changed", idleMs);
    report("orbit step -> frame (du, dv move)", orbitMs, idle.median);
    report("  edit (document, undo step, panels)", editMs);
    report("  of which the preview's paintGL", paintMs);
    report("point drag -> frame", dragMs, idle.median);
    report("drag end -> refined frame", refineMs, idle.median);
    report("slider drag -> frame", sliderMs, idle.median);
    report("scrub -> frame", scrubMs, idle.median);
    if (poseMs.empty()) std::printf("pose drag: the ring was not found in the preview\n");
    else report("pose drag on the hair -> frame", poseMs, idle.median);
    return 0;
}
