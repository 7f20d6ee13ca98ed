// The new-user workflow, scripted, with a screenshot after each step (for looking at and
// for docs/images): open the Studio on the sample, draw a second highlight in the UV
// canvas, tune it in the inspector, orbit to see it follow, save, bake a sequence.
//
//   xvfb-run -a -s "-screen 0 1600x1000x24" build/tests/gui/glint_studio_demo OUT_FOLDER
#include <cstdio>

#include <QDoubleSpinBox>

#include "glint/ui/document/document_helpers.hpp"
#include "glint/ui/document/document_session.hpp"
#include "glint/ui/dialogs/export_dialog.hpp"
#include "glint/ui/inspector/inspector.hpp"
#include "glint/ui/preview/preview_widget.hpp"
#include "glint/ui/canvas/uv_canvas.hpp"
#include "gui_test_support.hpp"

int main(int argc, char** argv) {
    glint::test::setUpGuiTestProcess();
    QApplication app(argc, argv);
    if (argc < 2) {
        std::fprintf(stderr, "usage: glint_studio_demo OUT_FOLDER\n");
        return 2;
    }
    const QDir out(QString::fromLocal8Bit(argv[1]));
    QDir().mkpath(out.path());
    auto window = glint::test::makeWindow();
    window->resize(1600, 1000);
    window->show();
    if (!QTest::qWaitForWindowExposed(window.get()) || !window->loadSample()) return 1;
    const auto shot = [&](const char* name) {
        QTest::qWait(200);
        const bool ok = window->saveScreenshot(out.filePath(QString::fromLatin1(name)));
        std::printf("%s %s\n", ok ? "wrote" : "FAILED", qPrintable(out.filePath(QString::fromLatin1(name))));
    };
    shot("1_first_run.png");

    auto* session = window->session();
    auto* canvas = window->uvCanvas();
    std::string id;
    session->edit(QStringLiteral("Add layer"), [&](glint::Document& d) { id = glint::ui::addHighlightLayer(d, "sparkle"); });
    session->setCurrentNode(QString::fromStdString(id));
    canvas->setTool(glint::ui::UvCanvas::Tool::Draw);
    for (const glm::dvec2 uv : {glm::dvec2(0.55, 0.72), glm::dvec2(0.64, 0.70), glm::dvec2(0.67, 0.77), glm::dvec2(0.60, 0.80)})
        QTest::mouseClick(canvas, Qt::LeftButton, {}, canvas->toWidget(uv).toPoint());
    QTest::keyClick(canvas, Qt::Key_Return);
    canvas->setTool(glint::ui::UvCanvas::Tool::Select);
    canvas->selectAll();
    canvas->toggleSmooth();
    const auto spin = [&](const std::string& name) {
        return window->inspector()->findChild<QDoubleSpinBox*>(QString::fromStdString("spin_" + id + "." + name));
    };
    spin("alpha_view")->setValue(0.4);
    spin("alpha_light")->setValue(0.8);
    spin("beta_view")->setValue(0.5);
    spin("softness")->setValue(0.01);
    shot("2_drawn_and_tuned.png");

    auto o = window->preview()->orbit();
    o.azimuth = 35.0;
    o.elevation = 18.0;
    window->preview()->setOrbit(o);
    shot("3_orbited.png");
    if (qEnvironmentVariableIsSet("GLINT_DEMO_DEBUG")) {
        window->preview()->settings().view = glint::render::DebugView::HighlightOnly;
        window->preview()->grabFramebuffer().save(out.filePath(QStringLiteral("dbg_direct.png")));
        window->preview()->settings().lookup = glint::render::HighlightLookup::CubeMap;
        window->preview()->grabFramebuffer().save(out.filePath(QStringLiteral("dbg_cube.png")));
        window->preview()->settings().view = glint::render::DebugView::Final;
    }

    const QString preset = out.filePath(QStringLiteral("demo.json"));
    std::printf("saved %s: %s\n", qPrintable(preset), window->saveTo(preset) ? "ok" : "FAILED");
    window->showExportDialog();
    auto* dlg = window->exportDialog();
    dlg->setFolder(out.filePath(QStringLiteral("bake")));
    dlg->setFrames(QStringLiteral("1-6"));
    if (!dlg->start()) std::printf("export refused: %s\n", qPrintable(dlg->lastError()));
    dlg->wait();
    std::printf("baked %lld files\n", static_cast<long long>(dlg->writtenFiles().size()));
    QTest::qWait(200);
    dlg->grab().save(out.filePath(QStringLiteral("4_export.png")));
    std::printf("command: %s\n", qPrintable(dlg->commandLine()));
    return 0;
}
