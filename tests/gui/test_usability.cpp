// Issue 14, what a new user tripped over: the export of an unsaved document and the
// command it shows (byte for byte), the view camera versus the shot camera, new layers
// that follow the view, Tab in the inspector, shortcuts in number fields, frame stepping
// inside the shot, points kept on the canvas with numeric u, v, export settings kept per
// document, the key button's tooltip and the user guide window.
#include <filesystem>
#include <fstream>
#include <functional>

#include <signal.h>
#include <iterator>

#include <QAbstractSpinBox>
#include <QAction>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QInputDialog>
#include <QLabel>
#include <QMessageBox>
#include <QProcess>
#include <QPushButton>
#include <QDockWidget>
#include <QScrollArea>
#include <QScrollBar>
#include <QSettings>
#include <QSignalSpy>
#include <QSlider>
#include <QTextBrowser>
#include <QTimer>
#include <QToolButton>
#include <QtTest>

#include "glint/graph/bake_job.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/preset.hpp"
#include "glint/io/mesh.hpp"
#include "glint/ui/animation/curve_editor.hpp"
#include "glint/ui/document/document_helpers.hpp"
#include "glint/ui/document/document_session.hpp"
#include "glint/ui/dialogs/export_dialog.hpp"
#include "glint/ui/inspector/inspector.hpp"
#include "glint/ui/preview/preview_widget.hpp"
#include "glint/ui/animation/timeline.hpp"
#include "glint/ui/canvas/uv_canvas.hpp"
#include "glint/ui/tool_strip.hpp"
#include "gui_test_support.hpp"

namespace fs = std::filesystem;
using glint::Document;

namespace {

std::string bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The words of a command line as a POSIX shell splits it (plain words and '...' quotes,
// the only quoting ExportDialog::commandLine writes).
QStringList shellWords(const QString& line) {
    QStringList out;
    QString word;
    bool inWord = false, quoted = false;
    for (qsizetype i = 0; i < line.size(); ++i) {
        const QChar c = line[i];
        if (quoted) {
            if (c == QLatin1Char('\'')) quoted = false;
            else word += c;
        } else if (c == QLatin1Char('\'')) {
            quoted = inWord = true;
        } else if (c == QLatin1Char('\\') && i + 1 < line.size()) {
            word += line[++i];
            inWord = true;
        } else if (c == QLatin1Char(' ')) {
            if (inWord) out << word;
            word.clear();
            inWord = false;
        } else {
            word += c;
            inWord = true;
        }
    }
    if (inWord) out << word;
    return out;
}

// Answers the next modal dialog (a message box, the sub-mesh picker) once it is up, the
// way a user would: `answer` presses its button and returns true.
void answerModal(std::function<bool(QWidget*)> answer, int tries = 500) {
    QTimer::singleShot(10, qApp, [answer, tries] {
        QWidget* w = QApplication::activeModalWidget();
        if (w != nullptr && answer(w)) return;
        if (tries > 0) answerModal(answer, tries - 1);
    });
}

std::function<bool(QWidget*)> press(QMessageBox::StandardButton which) {
    return [which](QWidget* w) {
        auto* box = qobject_cast<QMessageBox*>(w);
        if (box == nullptr || box->button(which) == nullptr) return false;
        box->button(which)->click();
        return true;
    };
}

double number(const Document& d, const std::string& node, const std::string& param) {
    return std::get<double>(*d.param(node, param));
}

}  // namespace

class UsabilityTest : public QObject {
    Q_OBJECT

    std::unique_ptr<glint::ui::MainWindow> window_;
    glint::ui::DocumentSession* session() { return window_->session(); }
    glint::ui::ExportDialog* dialog() { return window_->exportDialog(); }

    int runCommand(const QString& commandLine) {
        QStringList words = shellWords(commandLine);
        if (words.size() < 2 || words.front() != QStringLiteral("glint")) return -1;
        words.removeFirst();
        words << QStringLiteral("-q") << QStringLiteral("--progress") << QStringLiteral("none");
        QProcess p;
        p.start(glint::test::cliPath(), words);
        if (!p.waitForFinished(-1)) return -1;
        if (p.exitCode() != 0) qWarning() << p.readAllStandardError();
        return p.exitCode();
    }

    // Bakes with the dialog into `dir`, moves the images aside, runs the command the dialog
    // shows and checks that it writes the same files with the same bytes.
    void bakeAndReproduce(const fs::path& dir) {
        const QString command = dialog()->commandLine();
        QSignalSpy finished(dialog(), &glint::ui::ExportDialog::bakeFinished);
        QVERIFY(dialog()->start());
        dialog()->wait();
        QCOMPARE(finished.count(), 1);
        QVERIFY2(finished.at(0).at(0).toBool(), qPrintable(dialog()->lastError()));
        QCOMPARE(dialog()->commandLine(), command);   // baking changed nothing about it
        const fs::path ref = dir.parent_path() / (dir.filename().string() + "_studio");
        fs::create_directories(ref);
        std::vector<std::string> images;
        for (const QString& f : dialog()->writtenFiles()) {
            const fs::path p = f.toStdString();
            images.push_back(p.filename().string());
            fs::rename(p, ref / p.filename());
        }
        QVERIFY(!images.empty());
        QCOMPARE(runCommand(command), 0);
        for (const std::string& name : images) {
            QVERIFY2(fs::exists(dir / name), name.c_str());
            QVERIFY2(bytes(dir / name) == bytes(ref / name), ("differs from the Studio's bake: " + name).c_str());
        }
    }

    void setSmallJob(const fs::path& dir, std::vector<int> frames) {
        glint::BakeJob job;
        job.frames = std::move(frames);
        job.size = 16;
        job.threads = 1;
        dialog()->setJob(job, glint::test::qpath(dir), QStringLiteral("ring_{face}.####.png"));
    }

private slots:
    void init() {
        QSettings(QStringLiteral("Glint"), QStringLiteral("Glint Studio")).remove(QStringLiteral("export"));
        window_ = glint::test::makeWindow();
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        QVERIFY(window_->loadSample());
    }
    void cleanup() { window_.reset(); }

    // --- trust ---------------------------------------------------------------------------

    void unsavedDocumentBakesWhatTheCommandShows() {
        // The sample is untitled: after an edit (a point dragged, a weight changed) the
        // bake is of a snapshot, which the command names.
        session()->edit(QStringLiteral("drag"), [](Document& d) {
            auto shape = std::get<glint::Shape>(*d.param("ring", "shape"));
            shape.outlines[0].points[0].uv += glm::dvec2(0.01, 0.02);
            d.setParam("ring", "shape", shape);
            d.setParam("ring", "alpha_light", 0.3);
        });
        const fs::path dir = glint::test::scratchDir("usability_unsaved") / "out";
        setSmallJob(dir, {1, 2});
        window_->showExportDialog();
        QVERIFY(!dialog()->bakesSavedFile());
        QVERIFY(dialog()->notice().contains(QStringLiteral("not saved")));
        QVERIFY(dialog()->findChild<QPushButton*>(QStringLiteral("saveFirstButton"))->isVisibleTo(dialog()));
        const QString snapshot = dialog()->bakePresetPath();
        QVERIFY(snapshot.endsWith(QStringLiteral(".snapshot.json")));
        QVERIFY(dialog()->commandLine().contains(snapshot));
        bakeAndReproduce(dir);
        // The snapshot is the document as shown: it loads back equal in what it bakes.
        const Document back = glint::loadPreset(snapshot.toStdString());
        QCOMPARE(number(back, "ring", "alpha_light"), 0.3);

        // Saved, the command names the file and the bake reads it; an edit after that is
        // a snapshot again.
        const fs::path saved = dir.parent_path() / "saved.json";
        QVERIFY(window_->saveTo(glint::test::qpath(saved)));
        QVERIFY(dialog()->bakesSavedFile());
        QCOMPARE(dialog()->bakePresetPath(), glint::test::qpath(saved));
        QVERIFY(dialog()->notice().contains(QStringLiteral("Bakes the saved file")));
        QVERIFY(!dialog()->findChild<QPushButton*>(QStringLiteral("saveFirstButton"))->isVisibleTo(dialog()));
        const fs::path savedOut = dir.parent_path() / "saved_out";
        setSmallJob(savedOut, {2});
        bakeAndReproduce(savedOut);

        session()->edit(QStringLiteral("weight"), [](Document& d) { d.setParam("ring", "alpha_view", 0.5); });
        QVERIFY(!dialog()->bakesSavedFile());
        QVERIFY(dialog()->notice().contains(QStringLiteral("unsaved changes")));
        // "Save First" saves; then the saved file is baked.
        dialog()->findChild<QPushButton*>(QStringLiteral("saveFirstButton"))->click();
        QVERIFY(!session()->isModified());
        QVERIFY(dialog()->bakesSavedFile());
        QCOMPARE(number(glint::loadPreset(saved), "ring", "alpha_view"), 0.5);
    }

    void viewCameraVersusShotCamera() {
        glint::ui::PreviewWidget* pv = window_->preview();
        QVERIFY(pv->followsView());
        auto orbit = pv->orbit();
        orbit.azimuth = 55.0;
        orbit.elevation = 20.0;
        pv->setOrbit(orbit);
        // The view drives the ring (alpha_v = 1) and puts it where the shot camera doesn't.
        QVERIFY(session()->viewShotDifference().has_value());
        QCOMPARE(pv->drivingCamera(), QStringLiteral("view"));
        QTRY_VERIFY(pv->cameraBadgeText().contains(QStringLiteral("≠ shot camera")));
        QVERIFY(dialog()->notice().contains(QStringLiteral("the bake uses the shot camera")));

        // Key View into Shot: the shot camera gets the view's eye at this frame.
        session()->setCurrentFrame(3.0);
        pv->keyViewIntoShot();
        const Document& d = session()->document();
        const glint::Curve* eyeX = d.curve(glint::kSceneOwner, "camera.eye.x");
        QVERIFY(eyeX != nullptr);
        QVERIFY(eyeX->findKey(3.0).has_value());
        QVERIFY(!session()->viewShotDifference().has_value());
        QCOMPARE(pv->drivingCamera(), QStringLiteral("view=shot"));
        QTRY_VERIFY(pv->cameraBadgeText().contains(QStringLiteral("= shot camera")));
        QVERIFY(!dialog()->notice().contains(QStringLiteral("the bake uses the shot camera")));
        glint::EvalContext ctx = session()->evalContext();
        ctx.frame = 3.0;
        const glint::Evaluated ev = glint::evaluate(d, ctx);
        QVERIFY(glm::length(ev.scene.eye - pv->viewCamera().eye) < 1e-9);

        session()->undoStack()->undo();
        QVERIFY(session()->viewShotDifference().has_value());
        pv->setFollowsView(false);   // the shot camera drives the preview's highlight
        QCOMPARE(pv->drivingCamera(), QStringLiteral("shot"));
        QVERIFY(!session()->viewShotDifference().has_value());
        QTRY_VERIFY(pv->cameraBadgeText().contains(QStringLiteral("Shot camera drives")));

        // An orbit camera with animated azimuth (the animated sample): keyed as orbit angles
        // around its target, and the shot's eye at that frame is the view's.
        QVERIFY(window_->openPreset(glint::test::qpath(glint::test::resourceDir() / "angel_ring_animated.json")));
        pv->setFollowsView(true);
        QVERIFY(session()->document().scene.camera.orbit.has_value());
        session()->setCurrentFrame(7.0);
        orbit = pv->orbit();
        orbit.azimuth = -20.0;
        orbit.elevation = 12.0;
        pv->setOrbit(orbit);
        QVERIFY(session()->viewShotDifference().has_value());
        pv->keyViewIntoShot();
        QVERIFY(!session()->viewShotDifference().has_value());
        const glint::Document& animated = session()->document();
        QVERIFY(animated.curve(glint::kSceneOwner, "camera.orbit.azimuth")->findKey(7.0).has_value());
        QVERIFY(animated.curve(glint::kSceneOwner, "camera.orbit.distance")->findKey(7.0).has_value());
        glint::EvalContext at7 = session()->evalContext();
        at7.frame = 7.0;
        QVERIFY(glm::length(glint::evaluate(animated, at7).scene.eye - pv->viewCamera().eye) < 1e-9);
    }

    void newLayersFollowTheViewOrTheSelectedLayer() {
        // No layer to start from: the paper's view-following weights.
        Document d = session()->document();
        std::string how;
        const std::string fresh = glint::ui::addHighlightLayer(d, "fresh", {}, &how);
        QCOMPARE(number(d, fresh, "alpha_view"), 1.0);
        QCOMPARE(number(d, fresh, "alpha_light"), 0.0);
        QCOMPARE(number(d, fresh, "beta_view"), 1.0);
        QCOMPARE(number(d, fresh, "beta_light"), 0.0);
        QVERIFY(QString::fromStdString(how).contains(QStringLiteral("(1, 0, 1, 0)")));

        // + Layer with "ring" selected: its weights, said in the inspector.
        session()->edit(QStringLiteral("weights"), [](Document& doc) {
            doc.setParams("ring", {{"alpha_view", 0.7}, {"beta_light", 0.2}});
        });
        session()->setCurrentNode(QStringLiteral("ring"));
        auto* add = window_->findChild<QAction*>(QStringLiteral("addLayer"));
        QVERIFY(add);
        add->trigger();
        const QString id = session()->currentNode();
        QVERIFY(id != QStringLiteral("ring"));
        QCOMPARE(number(session()->document(), id.toStdString(), "alpha_view"), 0.7);
        QCOMPARE(number(session()->document(), id.toStdString(), "beta_light"), 0.2);
        QCOMPARE(number(session()->document(), id.toStdString(), "beta_view"),
                 number(session()->document(), "ring", "beta_view"));
        QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
        auto* note = window_->inspector()->findChild<QLabel*>(QStringLiteral("layerNote"));
        QVERIFY(note);
        QVERIFY(note->text().contains(QStringLiteral("from the layer 'ring'")));
    }

    // --- keyboard ------------------------------------------------------------------------

    void tabMovesBetweenValueFieldsAndNeverScrollsSideways() {
        session()->setCurrentNode(QStringLiteral("ring"));
        QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
        window_->activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(window_.get()));
        glint::ui::Inspector* inspector = window_->inspector();
        auto* first = inspector->findChild<QDoubleSpinBox*>(QStringLiteral("spin_ring.alpha_view"));
        QVERIFY(first);
        first->setFocus(Qt::TabFocusReason);
        QCOMPARE(QApplication::focusWidget(), first);
        QStringList visited;
        for (int i = 0; i < 12; ++i) {
            QTest::keyClick(QApplication::focusWidget(), Qt::Key_Tab);
            QWidget* w = QApplication::focusWidget();
            QVERIFY(w);
            if (!inspector->isAncestorOf(w)) break;   // past the last field
            visited << w->objectName();
            QVERIFY2(qobject_cast<QAbstractSpinBox*>(w) || qobject_cast<QComboBox*>(w) || qobject_cast<QAbstractButton*>(w),
                     qPrintable(w->objectName()));
            QVERIFY2(!qobject_cast<QToolButton*>(w) && !qobject_cast<QSlider*>(w), qPrintable(w->objectName()));
            QCOMPARE(inspector->horizontalScrollBar()->value(), 0);
        }
        QVERIFY(visited.size() >= 4);
        QCOMPARE(visited.front(), QStringLiteral("spin_ring.alpha_light"));
    }

    void noPanelCoversAnotherInALaptopSizedWindow() {
        // At 1280 x 800 the bottom docks' minimum widths did not fit beside the Inspector,
        // so QMainWindow drew the Curve Editor over its Guide Sphere and Toon Shading rows;
        // the Curve Editor's tool row now wraps instead.
        window_->resize(1280, 800);
        QTest::qWait(50);
        QCoreApplication::processEvents();
        const QList<QDockWidget*> docks = window_->findChildren<QDockWidget*>();
        QVERIFY(docks.size() >= 4);
        for (QDockWidget* a : docks)
            for (QDockWidget* b : docks) {
                if (a == b || !a->isVisible() || !b->isVisible() || a->isFloating() || b->isFloating()) continue;
                const QRect overlap = a->geometry().intersected(b->geometry());
                QVERIFY2(overlap.isEmpty() || overlap.width() * overlap.height() < 16,
                         qPrintable(a->objectName() + " overlaps " + b->objectName()));
            }
        auto* row = window_->findChild<glint::ui::ToolStrip*>(QStringLiteral("curveToolRow"));
        QVERIFY(row);
        QVERIFY(window_->findChild<QToolButton*>(QStringLiteral("curveFrameSelected")));
    }

    void shortcutsDoNotFireInNumberFieldsAndSteppingStaysInTheShot() {
        QVERIFY(window_->openPreset(glint::test::qpath(glint::test::resourceDir() / "angel_ring_animated.json")));
        session()->setCurrentNode(QStringLiteral("ring"));
        QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
        window_->activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(window_.get()));
        const glint::FrameRange range = session()->document().frameRange();
        QVERIFY(range.end > range.start + 2);
        session()->setCurrentFrame(range.start + 1.0);

        // Typing 0.5 into a number field types it; "." doesn't step the frame.
        auto* spin = window_->inspector()->findChild<QDoubleSpinBox*>(QStringLiteral("spin_ring.softness"));
        QVERIFY(spin);
        spin->setFocus(Qt::MouseFocusReason);
        spin->selectAll();
        QTest::keyClicks(spin, QStringLiteral("0.05"));
        QTest::keyClick(spin, Qt::Key_Return);
        QCOMPARE(session()->currentFrame(), range.start + 1.0);
        QCOMPARE(number(session()->document(), "ring", "softness"), 0.05);

        // With the preview focused "." and "," step, inside the range.
        window_->preview()->setFocus(Qt::MouseFocusReason);
        QTest::keyClick(window_->preview(), Qt::Key_Period);
        QCOMPARE(session()->currentFrame(), range.start + 2.0);
        auto* timeline = window_->findChild<glint::ui::Timeline*>(QStringLiteral("timeline"));
        QVERIFY(timeline);
        timeline->setLoop(false);
        session()->setCurrentFrame(range.end);
        QTest::keyClick(window_->preview(), Qt::Key_Period);
        QCOMPARE(session()->currentFrame(), static_cast<double>(range.end));   // stops at the end
        QVERIFY(session()->document().frameRange() == range);                  // the ruler stays
        timeline->setLoop(true);
        QTest::keyClick(window_->preview(), Qt::Key_Period);
        QCOMPARE(session()->currentFrame(), static_cast<double>(range.start));   // loops
        QTest::keyClick(window_->preview(), Qt::Key_Comma);
        QCOMPARE(session()->currentFrame(), static_cast<double>(range.end));
        timeline->setLoop(false);
        session()->setCurrentFrame(range.start);
        QTest::keyClick(window_->preview(), Qt::Key_Comma);
        QCOMPARE(session()->currentFrame(), static_cast<double>(range.start));
    }

    // --- panels --------------------------------------------------------------------------

    void panelsFollowTheSessionAfterUndo() {
        auto* timeline = window_->findChild<glint::ui::Timeline*>(QStringLiteral("timeline"));
        auto* curves = window_->findChild<glint::ui::CurveEditor*>();
        QVERIFY(timeline && curves);
        session()->setCurrentNode(QStringLiteral("ring"));
        // Key a channel of the ring, then add a layer (Draw mode), then undo the layer.
        QVERIFY(timeline->setKey() > 0);
        window_->findChild<QAction*>(QStringLiteral("addLayer"))->trigger();
        QCOMPARE(window_->uvCanvas()->tool(), glint::ui::UvCanvas::Tool::Draw);
        QVERIFY(session()->currentNode() != QStringLiteral("ring"));
        session()->undoStack()->undo();
        // The new layer is gone: every panel shows the first layer, the canvas selects.
        QCOMPARE(session()->currentNode(), QStringLiteral("ring"));
        QCOMPARE(window_->inspector()->targetNode(), QStringLiteral("ring"));
        QCOMPARE(timeline->keyOwner(), std::string("ring"));
        QVERIFY(!curves->channels().empty());
        QCOMPARE(curves->channels().front().owner, std::string("ring"));
        QCOMPARE(window_->uvCanvas()->tool(), glint::ui::UvCanvas::Tool::Select);
        // The "Keyed ..." text was about the state before; undoing the key clears it.
        session()->undoStack()->undo();
        QVERIFY(timeline->statusMessage().isEmpty());
        QVERIFY(curves->statusMessage().isEmpty());

        // The curve editor reframes when the shot's range is set: frame 480 comes in view.
        auto* view = curves->findChild<glint::ui::CurveView*>();
        QVERIFY(view);
        const glint::FrameRange was = session()->document().frameRange();
        QVERIFY(was.end < 300);
        QVERIFY(view->toScreen(480.0, 0.0).x() > view->width());
        QVERIFY(timeline->setFrameRange(1, 480));
        QVERIFY(view->toScreen(480.0, 0.0).x() <= view->width());
        QVERIFY(view->toScreen(1.0, 0.0).x() >= 0.0);
    }

    void draggedPointsStayOnTheCanvasAndTakeNumericUv() {
        session()->setCurrentNode(QStringLiteral("ring"));
        glint::ui::UvCanvas* canvas = window_->uvCanvas();
        canvas->setSelection({{0, 0}, {0, 1}});
        canvas->moveSelection({0.0, 5.0});
        const auto shape = canvas->layerShape();
        for (const auto& p : shape.outlines[0].points) QVERIFY(p.uv.y <= 1.0 && p.uv.y >= 0.0);
        QCOMPARE(std::max(shape.outlines[0].points[0].uv.y, shape.outlines[0].points[1].uv.y), 1.0);

        // A mouse drag far above the canvas: the point stops at v = 1.
        canvas->setSelection({{0, 2}});
        const QPointF at = canvas->toWidget(canvas->layerShape().outlines[0].points[2].uv);
        QTest::mousePress(canvas, Qt::LeftButton, {}, at.toPoint());
        QMouseEvent move(QEvent::MouseMove, QPointF(at.x(), -400.0), canvas->mapToGlobal(QPointF(at.x(), -400.0)),
                         Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
        QApplication::sendEvent(canvas, &move);
        QTest::mouseRelease(canvas, Qt::LeftButton, {}, QPoint(static_cast<int>(at.x()), -400));
        QCOMPARE(canvas->layerShape().outlines[0].points[2].uv.y, 1.0);

        // Numeric u, v of the selection.
        canvas->setSelection({{0, 3}});
        auto* u = window_->findChild<QDoubleSpinBox*>(QStringLiteral("pointU"));
        auto* v = window_->findChild<QDoubleSpinBox*>(QStringLiteral("pointV"));
        QVERIFY(u && v && u->isEnabled());
        u->setValue(0.3125);
        v->setValue(0.6);
        const auto p = canvas->layerShape().outlines[0].points[3].uv;
        QCOMPARE(p.x, 0.3125);
        QVERIFY(std::abs(p.y - 0.6) < 1e-12);
        QVERIFY(std::abs(v->value() - 0.6) < 1e-9);
    }

    void exportSettingsAreKeptPerDocument() {
        const fs::path dir = glint::test::scratchDir("usability_settings");
        QVERIFY(window_->saveTo(glint::test::qpath(dir / "a.json")));
        QVERIFY(window_->saveTo(glint::test::qpath(dir / "b.json")));
        QVERIFY(window_->openPreset(glint::test::qpath(dir / "a.json")));
        glint::BakeJob job;
        job.frames = {3, 4};
        job.size = 40;
        dialog()->setJob(job, glint::test::qpath(dir / "a_out"), QStringLiteral("a_{face}.####.png"));
        window_->showExportDialog();
        dialog()->close();   // closing keeps them
        QVERIFY(window_->openPreset(glint::test::qpath(dir / "b.json")));
        QCOMPARE(dialog()->job().size, 256);   // b has none stored: the defaults
        QVERIFY(dialog()->job().frames.empty());
        QVERIFY(window_->openPreset(glint::test::qpath(dir / "a.json")));
        QCOMPARE(dialog()->job().size, 40);
        QVERIFY(dialog()->job().frames == (std::vector<int>{3, 4}));
        QVERIFY(dialog()->commandLine().contains(QStringLiteral("a_out/a_{face}.####.png")));
        // A new window (the next session) finds them too.
        window_.reset();
        window_ = glint::test::makeWindow();
        QVERIFY(window_->openPreset(glint::test::qpath(dir / "a.json")));
        QCOMPARE(dialog()->job().size, 40);
    }

    // --- modal prompts, answered as a user would ------------------------------------------

    void modalPromptsAreAnsweredProgrammatically() {
        // Unsaved changes: Cancel keeps them and stops, Discard goes on, Save writes them.
        session()->edit(QStringLiteral("edit"), [](Document& d) { d.setParam("ring", "alpha_view", 0.4); });
        answerModal(press(QMessageBox::Cancel));
        QVERIFY(!window_->maybeSave());
        QVERIFY(session()->isModified());
        answerModal(press(QMessageBox::Discard));
        QVERIFY(window_->maybeSave());
        const fs::path dir = glint::test::scratchDir("usability_modal");
        QVERIFY(window_->saveTo(glint::test::qpath(dir / "doc.json")));
        session()->edit(QStringLiteral("edit"), [](Document& d) { d.setParam("ring", "alpha_view", 0.6); });
        answerModal(press(QMessageBox::Save));
        QVERIFY(window_->maybeSave());
        QVERIFY(!session()->isModified());
        QCOMPARE(number(glint::loadPreset(dir / "doc.json"), "ring", "alpha_view"), 0.6);

        // Recovery after a crash: Yes brings the autosaved state back as one undo step.
        const fs::path recovery = dir / "recovery";
        fs::create_directories(recovery);
        long dead = 999999;
        while (::kill(static_cast<pid_t>(dead), 0) == 0) ++dead;
        Document crashed = session()->document();
        crashed.setParam("ring", "alpha_light", 0.7);
        glint::savePreset(crashed, recovery / ("autosave-" + std::to_string(dead) + ".json"));
        auto fresh = glint::test::makeWindow(glint::test::qpath(recovery));
        answerModal(press(QMessageBox::Yes));
        QVERIFY(fresh->offerRecovery());
        QCOMPARE(number(fresh->session()->document(), "ring", "alpha_light"), 0.7);
        QVERIFY(fresh->session()->isModified());
        fresh.reset();

        // The sub-mesh picker of Import Mesh: the hair is picked from the list.
        const QString fbx = QStringLiteral("/usr/share/assimp/models/FBX/cubes_with_names.fbx");
        if (!QFileInfo::exists(fbx)) QSKIP("Debian's assimp-testmodels is not installed (scripts/setup-deps.sh)");
        answerModal([](QWidget* w) {
            auto* picker = qobject_cast<QInputDialog*>(w);
            if (picker == nullptr) return false;
            for (const QString& item : picker->comboBoxItems())
                if (item.startsWith(QStringLiteral("Cube3"))) picker->setTextValue(item);
            picker->accept();
            return true;
        });
        QVERIFY(window_->importMesh(fbx));
        QVERIFY(session()->highlightSubMesh().has_value());
        QCOMPARE(session()->highlightSubMesh(), glint::findSubMesh(*session()->mesh(), "Cube3"));
    }

    void keyTooltipHasItsBoxAndTheGuideOpens() {
        session()->setCurrentNode(QStringLiteral("ring"));
        QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
        auto* key = window_->inspector()->findChild<QToolButton*>(QStringLiteral("key_ring.alpha_view"));
        QVERIFY(key);
        // An unscoped style sheet would style the tooltip too (bare text, no box).
        QVERIFY(key->styleSheet().trimmed().startsWith(QStringLiteral("QToolButton {")));
        QVERIFY(!key->toolTip().isEmpty());

        QWidget* guide = window_->showUserGuide();
        QVERIFY(guide && guide->isVisible());
        auto* browser = guide->findChild<QTextBrowser*>(QStringLiteral("userGuideBrowser"));
        QVERIFY(browser);
        const QString text = browser->toPlainText();
        QVERIFY(text.contains(QStringLiteral("Glint Studio")));
        QVERIFY(text.contains(QStringLiteral("Shortcuts")));
        QVERIFY(text.contains(QStringLiteral("Ctrl+Shift+Z")));
    }
};

GLINT_GUI_TEST_MAIN(UsabilityTest)
#include "test_usability.moc"
