// The defects a new user's walkthrough of the Studio found (issue 28), one test each,
// each failing before its fix: controls out of reach at 1280×800, nodes added unwired and
// on top of others, a stale engine-export notice after Save As, Escape in a number field,
// the small ones of item 5, and the preview's overlays in a small view.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDialog>
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QMenu>
#include <QProcess>
#include <QProcessEnvironment>
#include <QRegularExpression>
#include <QScrollArea>
#include <QAbstractButton>
#include <QSignalSpy>
#include <QTextBlock>
#include <QTextBrowser>
#include <QTextFragment>
#include <QTextImageFormat>
#include <QToolButton>
#include <QtTest>

#include "glint/graph/preset.hpp"
#include "glint/ui/animation/curve_editor.hpp"
#include "glint/ui/canvas/uv_canvas.hpp"
#include "glint/ui/dialogs/engine_export_dialog.hpp"
#include "glint/ui/inspector/inspector.hpp"
#include "glint/ui/document/document_helpers.hpp"
#include "glint/ui/document/document_session.hpp"
#include "glint/ui/node_editor/node_editor.hpp"
#include "glint/ui/preview/preview_widget.hpp"
#include "glint/ui/tool_strip.hpp"
#include "gui_test_support.hpp"

namespace fs = std::filesystem;
using glint::Document;

class WalkthroughDefectsTest : public QObject {
    Q_OBJECT

    std::unique_ptr<glint::ui::MainWindow> window_;
    glint::ui::DocumentSession* session() { return window_->session(); }

    void showAt(int w, int h) {
        window_->resize(w, h);
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        QApplication::processEvents();
    }

    // Every button, list and check box of a bar lies within the bar and is shown.
    static QStringList unreachable(QWidget* bar) {
        QStringList out;
        for (QWidget* w : bar->findChildren<QWidget*>()) {
            if (!qobject_cast<QToolButton*>(w) && !qobject_cast<QComboBox*>(w) && !qobject_cast<QCheckBox*>(w)) continue;
            if (w->parentWidget() != bar) continue;
            const QString name = !w->objectName().isEmpty() ? w->objectName()
                                 : qobject_cast<QToolButton*>(w) ? qobject_cast<QToolButton*>(w)->text()
                                 : qobject_cast<QCheckBox*>(w)  ? qobject_cast<QCheckBox*>(w)->text()
                                                                : QStringLiteral("?");
            if (!w->isVisible() || !bar->rect().contains(w->geometry())) out << name;
        }
        return out;
    }

private slots:
    void init() {
        window_ = glint::test::makeWindow();
        QVERIFY(window_->loadSample());
        session()->setCurrentNode(QStringLiteral("ring"));
    }
    void cleanup() { window_.reset(); }

    // 1. Every control of the preview's and the canvas's tool bars is on screen at
    //    1280×800 and 1600×1000 (the bars wrap), + Layer at 1600 and 1920 too; Follows view
    //    and the Pose tool are in the View menu.
    void everyActionIsReachableInASmallWindow() {
        for (const QSize size : {QSize(1280, 800), QSize(1600, 1000), QSize(1920, 1080)}) {
            showAt(size.width(), size.height());
            QTRY_VERIFY(window_->previewPanel()->toolBar()->isVisible());
            for (QWidget* bar : {window_->previewPanel()->toolBar(),
                                 static_cast<QWidget*>(window_->canvasPanel()->toolBar()),
                                 window_->findChild<QWidget*>(QStringLiteral("canvasLayerBar")),
                                 window_->findChild<QWidget*>(QStringLiteral("curveToolRow"))}) {
                QVERIFY2(bar->width() <= bar->parentWidget()->width(),   // not a row scrolled or cut off sideways
                         qPrintable(QStringLiteral("%1 wide: %2 is %3 px in %4 px")
                                        .arg(size.width()).arg(bar->objectName()).arg(bar->width())
                                        .arg(bar->parentWidget()->width())));
                const QStringList missing = unreachable(bar);
                QVERIFY2(missing.isEmpty(), qPrintable(QStringLiteral("%1x%2 %3: %4")
                                                           .arg(size.width()).arg(size.height())
                                                           .arg(bar->objectName(), missing.join(QStringLiteral(", ")))));
            }
            // The inspector scrolls only up and down: its rows (the Poses section's buttons
            // too) fit its width, none is cut off at the right.
            QScrollArea* inspector = window_->inspector();
            QTRY_VERIFY(inspector->widget()->isVisible());
            const QRect page = inspector->viewport()->rect();
            QVERIFY2(inspector->widget()->width() <= page.width(),
                     qPrintable(QStringLiteral("%1 wide: the inspector's page is %2 px in a %3 px view")
                                    .arg(size.width()).arg(inspector->widget()->width()).arg(page.width())));
            for (QAbstractButton* b : inspector->widget()->findChildren<QAbstractButton*>()) {
                if (!b->isVisible()) continue;
                const QRect at(b->mapTo(inspector->viewport(), QPoint(0, 0)), b->size());
                QVERIFY2(at.right() <= page.right(), qPrintable(QStringLiteral("%1 wide: %2 (%3) is cut off at the right")
                                                                    .arg(size.width()).arg(b->text(), b->objectName())));
            }
            auto* addLayer = window_->findChild<QAction*>(QStringLiteral("addLayer"));
            QVERIFY(addLayer);
            bool shown = false;
            for (QToolButton* b : window_->findChildren<QToolButton*>())
                if (b->defaultAction() == addLayer) shown = shown || b->isVisible();
            QVERIFY2(shown, qPrintable(QStringLiteral("+ Layer hidden at %1 wide").arg(size.width())));
        }
        QStringList menu;
        for (QAction* a : window_->viewMenu()->actions()) menu << a->objectName();
        QVERIFY(menu.contains(QStringLiteral("followsViewAction")));
        QVERIFY(menu.contains(QStringLiteral("poseToolAction")));
        auto* follows = window_->findChild<QAction*>(QStringLiteral("followsViewAction"));
        follows->setChecked(false);
        QVERIFY(!window_->preview()->followsView());
        QVERIFY(!window_->findChild<QCheckBox*>(QStringLiteral("followView"))->isChecked());   // in step
        follows->setChecked(true);
        QVERIFY(window_->preview()->followsView());
    }

    // 2. A highlight added from + Add node is wired on top of the sphere's layers and
    //    placed below the last layer; operations added from the search go into the
    //    selected layer's chain next to it; no two nodes overlap.
    void addedNodesAreWiredAndDoNotOverlap() {
        showAt(1280, 800);
        auto* editor = window_->findChild<glint::ui::NodeEditor*>();
        QVERIFY(editor);
        const QString added = editor->addNode(QStringLiteral("highlight"), editor->nodeScenePos(QStringLiteral("sphere")), false);
        QVERIFY(!added.isEmpty());
        const auto layers = session()->document().inputsOf("sphere", "layers");
        QVERIFY(!layers.empty());
        QCOMPARE(QString::fromStdString(layers.back().fromNode), added);   // on top
        QVERIFY(glint::evaluate(session()->document(), session()->evalContext()).sphere.layers.size() >= 2);
        session()->setCurrentNode(QStringLiteral("ring"));
        const QString turn = editor->addNode(QStringLiteral("rotate"), editor->nodeScenePos(QStringLiteral("sphere")), false);
        session()->setCurrentNode(turn);
        const QString split = editor->addNode(QStringLiteral("split"), editor->nodeScenePos(QStringLiteral("sphere")), false);
        QVERIFY(!turn.isEmpty() && !split.isEmpty());
        QVERIFY(glint::layerSourceOf(session()->document(), split.toStdString()) == std::optional<std::string>("ring"));
        QApplication::processEvents();
        // Each node's box (its title and ports) clear of every other's.
        const Document& d = session()->document();
        std::vector<std::pair<QString, QRectF>> boxes;
        for (const glint::Node& n : d.nodes()) {
            const QPointF at = editor->nodeScenePos(QString::fromStdString(n.id));
            boxes.emplace_back(QString::fromStdString(n.id), QRectF(at, QSizeF(180.0, 60.0)));
        }
        for (std::size_t i = 0; i < boxes.size(); ++i)
            for (std::size_t j = i + 1; j < boxes.size(); ++j)
                QVERIFY2(!boxes[i].second.intersects(boxes[j].second),
                         qPrintable(boxes[i].first + QStringLiteral(" overlaps ") + boxes[j].first));
        // Next to what it follows: the rotate right of the ring.
        QVERIFY(editor->nodeScenePos(turn).x() > editor->nodeScenePos(QStringLiteral("ring")).x());
    }

    // 3. Export to Engine opened right after Save As says the saved file is what the
    //    command exports, and names it.
    void engineExportAfterSaveAsIsCurrent() {
        const fs::path dir = glint::test::scratchDir("defects_export");
        auto* dlg = window_->engineExportDialog();
        QVERIFY(dlg->notice().contains(QStringLiteral("not saved")));
        QVERIFY(window_->saveTo(glint::test::qpath(dir / "ring.json")));
        QVERIFY(!session()->isModified());
        window_->showEngineExportDialog();
        QVERIFY2(dlg->notice().contains(QStringLiteral("exports the saved file")), qPrintable(dlg->notice()));
        QVERIFY2(dlg->commandLine().contains(glint::test::qpath(dir / "ring.json")), qPrintable(dlg->commandLine()));
        // 5. GUI words in GUI errors: a non-empty folder names the dialog's check box, not --force.
        fs::create_directories(dir / "pkg");
        std::ofstream(dir / "pkg" / "other.txt") << "x";
        dlg->setFolder(glint::test::qpath(dir / "pkg"));
        dlg->setReplace(false);
        QVERIFY(!dlg->exportPackage());
        QVERIFY2(!dlg->lastError().contains(QStringLiteral("--force")), qPrintable(dlg->lastError()));
        QVERIFY2(dlg->lastError().contains(QStringLiteral("Replace the folder")), qPrintable(dlg->lastError()));
        dlg->close();
    }

    // 4. Escape in a number field (the curve editor's Value) puts back the shown value:
    //    nothing typed is committed when the field loses focus.
    void escapeCancelsTypingInANumberField() {
        showAt(1280, 800);
        session()->edit(QStringLiteral("keys"), [](Document& d) {
            d.setKey("ring", "alpha_view", 1.0, 1.0);
            d.setKey("ring", "alpha_view", 24.0, 0.5);
        });
        auto* curves = window_->findChild<glint::ui::CurveEditor*>();
        QVERIFY(curves);
        curves->setSelectedKeys({{"ring", "alpha_view", 1}});
        auto* value = curves->findChild<QDoubleSpinBox*>(QStringLiteral("curveKeyValue"));
        QVERIFY(value && value->isEnabled());
        QCOMPARE(value->value(), 0.5);
        value->window()->activateWindow();
        value->setFocus();
        QTRY_VERIFY(value->hasFocus());
        auto* edit = value->findChild<QLineEdit*>();
        edit->selectAll();
        QTest::keyClicks(value, QStringLiteral("0.77"));
        QVERIFY(edit->text().contains(QStringLiteral("0.77")));
        QTest::keyClick(value, Qt::Key_Escape);
        window_->preview()->setFocus();   // the next click elsewhere
        QApplication::processEvents();
        QCOMPARE(session()->document().curve("ring", "alpha_view")->key(1).value, 0.5);
        QCOMPARE(value->value(), 0.5);
    }

    // 5. Save As into another folder adds no undo step, and undo still names the mesh.
    void saveAsAddsNoUndoStep() {
        const fs::path dir = glint::test::scratchDir("defects_save_as") / "deeper";
        fs::create_directories(dir);
        session()->edit(QStringLiteral("edit"), [](Document& d) { d.setParam("ring", "alpha_view", 0.3); });
        QVERIFY(window_->saveTo(glint::test::qpath(dir / "first.json")));
        const int steps = session()->undoStack()->count();
        const fs::path other = glint::test::scratchDir("defects_save_as_other");
        QVERIFY(window_->saveTo(glint::test::qpath(other / "second.json")));
        QCOMPARE(session()->undoStack()->count(), steps);
        QVERIFY(glint::loadPreset(other / "second.json") == session()->document());
        session()->undoStack()->undo();   // back before the edit: the mesh path still fits the file's folder
        QVERIFY(fs::equivalent(glint::resolveMeshPath(session()->document(), other / "second.json"),
                               glint::test::resourceDir() / "hair_sample.obj"));
    }

    // 5. After an undo that shrinks the shot's range the frame is in the range.
    void undoKeepsTheFrameInTheRange() {
        session()->edit(QStringLiteral("Add split"), [](Document& d) {
            d.addNode("cut", "split");
            d.setKey("cut", "gap", 1.0, 0.0);
            d.setKey("cut", "gap", 24.0, 0.1);
        });
        QCOMPARE(session()->document().frameRange().end, 24);
        session()->setCurrentFrame(12.0);
        session()->undoStack()->undo();
        const glint::FrameRange r = session()->document().frameRange();
        QVERIFY2(session()->currentFrame() >= r.start && session()->currentFrame() <= r.end,
                 qPrintable(QStringLiteral("frame %1 outside %2-%3").arg(session()->currentFrame()).arg(r.start).arg(r.end)));
    }

    // 5. The greyed u, v fields show no old value once nothing is selected (after undo).
    void emptySelectionShowsNoStaleCoordinates() {
        auto* canvas = window_->uvCanvas();
        canvas->setSelection({{0, 1}});
        auto* u = window_->findChild<QDoubleSpinBox*>(QStringLiteral("pointU"));
        auto* v = window_->findChild<QDoubleSpinBox*>(QStringLiteral("pointV"));
        canvas->moveSelection({0.05, 0.02});
        QVERIFY(!u->text().isEmpty());
        canvas->clearSelection();
        session()->undoStack()->undo();
        QVERIFY(!u->isEnabled());
        QVERIFY2(u->findChild<QLineEdit*>()->text().isEmpty(), qPrintable(u->text()));
        QVERIFY(v->findChild<QLineEdit*>()->text().isEmpty());
    }

    // 5. A point dragged past the right edge keeps its u (the shape wraps) and the canvas
    //    says so and draws where it lands.
    void uPastTheSeamIsShownAndSaid() {
        showAt(1280, 800);
        auto* canvas = window_->uvCanvas();
        canvas->setSelection({{0, 0}});
        const glm::dvec2 uv = canvas->layerShape().outlines[0].points[0].uv;
        QSignalSpy status(canvas, &glint::ui::UvCanvas::statusMessage);
        const QPointF at = canvas->toWidget(uv);
        const QPointF to = canvas->toWidget({1.3, uv.y});
        QTest::mousePress(canvas, Qt::LeftButton, {}, at.toPoint());
        QMouseEvent move(QEvent::MouseMove, to, canvas->mapToGlobal(to), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
        QApplication::sendEvent(canvas, &move);
        QTest::mouseRelease(canvas, Qt::LeftButton, {}, to.toPoint());
        const double u = canvas->layerShape().outlines[0].points[0].uv.x;
        QVERIFY2(u > 1.0, qPrintable(QString::number(u)));
        bool said = false;
        for (const auto& s : status) said = said || s.front().toString().contains(QStringLiteral("wraps"));
        QVERIFY(said);
        canvas->update();   // the read-out is set when the canvas paints, which a busy window may do later
        QTRY_VERIFY2(canvas->hudText().contains(QStringLiteral("wrap")), qPrintable(canvas->hudText()));
    }

    // 5. About names the version; the guide's images fit the window; Ctrl+A selects all points.
    void aboutGuideAndSelectAll() {
        QVERIFY2(window_->aboutText().contains(QRegularExpression(QStringLiteral("Glint Studio [0-9]+\\.[0-9]+\\.[0-9]+"))),
                 qPrintable(window_->aboutText()));
        QWidget* guide = window_->showUserGuide();
        guide->resize(700, 600);
        QVERIFY(QTest::qWaitForWindowExposed(guide));
        QApplication::processEvents();
        auto* browser = guide->findChild<QTextBrowser*>(QStringLiteral("userGuideBrowser"));
        int images = 0;
        for (QTextBlock b = browser->document()->begin(); b.isValid(); b = b.next())
            for (auto it = b.begin(); !it.atEnd(); ++it)
                if (it.fragment().charFormat().isImageFormat()) {
                    ++images;
                    const double w = it.fragment().charFormat().toImageFormat().width();
                    QVERIFY2(w > 0.0 && w <= browser->viewport()->width(),
                             qPrintable(QStringLiteral("image %1 px in a %2 px page").arg(w).arg(browser->viewport()->width())));
                }
        QVERIFY(images > 0);
        guide->close();
        showAt(1280, 800);
        window_->activateWindow();   // the guide had the focus: the menu's shortcut is the main window's
        QVERIFY(QTest::qWaitForWindowActive(window_.get()));
        window_->preview()->setFocus();
        QTest::keyClick(window_.get(), Qt::Key_A, Qt::ControlModifier);
        std::size_t points = 0;
        for (const auto& o : window_->uvCanvas()->layerShape().outlines) points += o.points.size();
        QCOMPARE(window_->uvCanvas()->selection().size(), points);
    }

    // 5. glint-studio --help needs no display.
    void helpNeedsNoDisplay() {
        QProcess p;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.remove(QStringLiteral("DISPLAY"));
        env.remove(QStringLiteral("WAYLAND_DISPLAY"));
        env.remove(QStringLiteral("QT_QPA_PLATFORM"));
        p.setProcessEnvironment(env);
        p.start(QStringLiteral(GLINT_STUDIO_PATH), {QStringLiteral("--help")});
        QVERIFY(p.waitForFinished(60000));
        QCOMPARE(p.exitCode(), 0);
        const QString out = QString::fromUtf8(p.readAllStandardOutput());
        QVERIFY2(out.contains(QStringLiteral("--screenshot")), qPrintable(out + QString::fromUtf8(p.readAllStandardError())));
    }

    // 6. At 1280×800 the preview's read-out, camera badge and light ball are small and
    //    clear of each other: together under a fifth of the view.
    void overlaysStayOutOfTheWayInASmallView() {
        showAt(1280, 800);
        auto* pv = window_->preview();
        QTRY_VERIFY(pv->hasRenderer() || !pv->rendererError().isEmpty());
        pv->setFollowsView(true);
        auto o = pv->orbit();
        o.azimuth = 50.0;   // the view and the shot camera disagree: the long badge
        pv->setOrbit(o);
        pv->grabFramebuffer();
        QApplication::processEvents();
        QVERIFY2(pv->width() < glint::ui::PreviewWidget::kCompactWidth || pv->height() < glint::ui::PreviewWidget::kCompactHeight,
                 qPrintable(QStringLiteral("preview %1x%2").arg(pv->width()).arg(pv->height())));
        const std::vector<QRect> rects = pv->overlayRects();
        QVERIFY(rects.size() >= 2);
        double area = 0.0;
        for (std::size_t i = 0; i < rects.size(); ++i) {
            area += static_cast<double>(rects[i].width()) * rects[i].height();
            QVERIFY(pv->rect().contains(rects[i]));
            for (std::size_t j = i + 1; j < rects.size(); ++j) QVERIFY(!rects[i].intersects(rects[j]));
        }
        const double share = area / (static_cast<double>(pv->width()) * pv->height());
        QVERIFY2(share < 0.2, qPrintable(QStringLiteral("overlays cover %1% of %2x%3").arg(100.0 * share).arg(pv->width()).arg(pv->height())));
        QVERIFY(pv->readout().contains(QStringLiteral("θ(e)")));   // all of it still there (its tool tip)
    }
};

GLINT_GUI_TEST_MAIN(WalkthroughDefectsTest)
#include "test_walkthrough_defects.moc"
