// The "Done when" walk-through of issue 10 (shape operations), through the Studio's own
// panels as a new user goes: the sample's angel ring selected in the node editor, a rotate
// and a split added from the Tab search into its chain, the angle set and the split's gap
// keyed over the shot in the inspector, the result seen on the hair while orbiting the
// preview and at both ends of the shot, the shot baked from File ▸ Export, the document
// saved, and `glint bake` on the saved file writing the same files, byte for byte.
//
// The slots run in order on one window, each step on the state the one before left.
// Through the UI: node selection (clicks in the node editor), adding nodes (Tab, typing,
// Enter), the inspector's spin boxes and key buttons, the preview's frames, the Export
// dialog (File ▸ Export, its fields, its Bake button). Through the nearest public API, as
// the other GUI tests do: the current frame (DocumentSession::setCurrentFrame, what the
// timeline does), the orbit (PreviewWidget::setOrbit, what a drag in the view does), the
// frame grabs (QOpenGLWidget::grabFramebuffer), Save As without its file dialog
// (MainWindow::saveTo) and the spin boxes' values (QDoubleSpinBox::setValue).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <QAction>
#include <QCursor>
#include <QDoubleSpinBox>
#include <QGraphicsScene>
#include <QGraphicsView>
#include <QLineEdit>
#include <QMenuBar>
#include <QProcess>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTemporaryDir>
#include <QToolButton>
#include <QtTest>

#include "glint/graph/edit_ops.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/preset.hpp"
#include "glint/ui/document/document_session.hpp"
#include "glint/ui/dialogs/export_dialog.hpp"
#include "glint/ui/inspector/inspector.hpp"
#include "glint/ui/node_editor/node_editor.hpp"
#include "glint/ui/preview/preview_widget.hpp"
#include "gui_test_support.hpp"

using namespace glint;
namespace fs = std::filesystem;

namespace {

using glint::test::differingPixels;

std::string bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> listing(const fs::path& dir) {
    std::vector<std::string> names;
    if (!fs::is_directory(dir)) return names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

constexpr double kAngle = 25.0;   // the rotate's angle, degrees
constexpr double kGap = 0.05;     // the split's gap at frame 24, v units
constexpr int kLastFrame = 24;

}  // namespace

class WalkthroughOperationsTest : public QObject {
    Q_OBJECT

    std::unique_ptr<ui::MainWindow> window_;
    QTemporaryDir tmp_;
    ui::DocumentSession* session() { return window_->session(); }
    ui::Inspector* inspector() { return window_->inspector(); }
    ui::PreviewWidget* preview() { return window_->preview(); }
    ui::NodeEditor* editor() { return window_->findChild<ui::NodeEditor*>(); }
    const Document& doc() { return session()->document(); }
    fs::path tmp(const std::string& name) const { return fs::path(tmp_.path().toStdString()) / name; }

    // An inspector widget by object name, after the rebuild a change of node leaves behind.
    template <class W>
    W* widget(const QString& name) {
        QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
        W* w = inspector()->findChild<W*>(name);
        if (!w) qWarning() << "no inspector widget" << name;
        return w;
    }

    // A point of the node editor's viewport with room for a new node around it (nothing of
    // the graph there), so that each added node can be clicked on its own afterwards.
    QPoint freeSpot() {
        QGraphicsView* view = editor()->view();
        const QSize s = view->viewport()->size();
        for (const double fy : {0.78, 0.22, 0.5})
            for (const double fx : {0.2, 0.5, 0.8, 0.35, 0.65}) {
                const QPoint p(static_cast<int>(s.width() * fx), static_cast<int>(s.height() * fy));
                const QPointF c = view->mapToScene(p);
                if (editor()->scene()->items(QRectF(c.x() - 110.0, c.y() - 30.0, 220.0, 150.0)).isEmpty()) return p;
            }
        return {s.width() / 2, s.height() * 3 / 4};
    }

    // Tab over the node editor at a free spot, type the type's name, Enter.
    void addFromSearch(const QString& type) {
        ui::NodeEditor* e = editor();
        QCursor::setPos(e->view()->viewport()->mapToGlobal(freeSpot()));
        QTest::keyClick(e->view(), Qt::Key_Tab);
        ui::NodeSearchPopup* popup = e->searchPopup();
        QVERIFY(popup);
        QTest::keyClicks(popup->searchField(), type);
        QCOMPARE(popup->visibleTypes(), QStringList{type});
        QTest::keyClick(popup->searchField(), Qt::Key_Return);
        QTRY_VERIFY(e->searchPopup() == nullptr);
        QVERIFY2(doc().findNode(type.toStdString()), qPrintable(e->statusMessage()));
        QCOMPARE(session()->currentNode(), type);   // the node just added is selected
    }

    // A click on a node's title in the node editor selects it (the session's current node).
    void clickNode(const QString& id) {
        QGraphicsView* view = editor()->view();
        const QPoint p = view->mapFromScene(editor()->nodeScenePos(id) + QPointF(40.0, 12.0));
        QVERIFY2(view->viewport()->rect().contains(p), qPrintable(id + QStringLiteral(" is not in view")));
        QTest::mouseClick(view->viewport(), Qt::LeftButton, {}, p);
        QCOMPARE(session()->currentNode(), id);
    }

    QImage frame() {
        const QImage img = preview()->grabFramebuffer();
        if (img.isNull()) qWarning() << "no frame from the preview";
        return img;
    }
    void orbitTo(double azimuth) {
        auto o = preview()->orbit();
        o.azimuth = azimuth;
        preview()->setOrbit(o);
    }

    int cli(const QStringList& args) {
        QProcess p;
        p.start(test::cliPath(), args);
        if (!p.waitForFinished(-1)) return -1;
        if (p.exitCode() != 0) qWarning() << p.readAllStandardError();
        return p.exitCode();
    }

private slots:
    void initTestCase() {
        QVERIFY(tmp_.isValid());
        window_ = test::makeWindow();
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        QVERIFY(window_->loadSample());
        QVERIFY(editor());
        // Small, quick preview frames (software GL under Xvfb).
        preview()->settings().cubeSize = 64;
        preview()->settings().samples = 1;
    }
    void cleanupTestCase() { window_.reset(); }

    // Step 1: the ring selected, rotate then split from the Tab search: ring -> rotate ->
    // split -> sphere, each operation's pivot on the ring as drawn.
    void addsRotateThenSplitIntoTheRingsChain() {
        clickNode(QStringLiteral("ring"));
        QVERIFY(!QTest::currentTestFailed());
        addFromSearch(QStringLiteral("rotate"));
        QVERIFY(!QTest::currentTestFailed());
        addFromSearch(QStringLiteral("split"));   // with rotate selected: after rotate
        QVERIFY(!QTest::currentTestFailed());
        QVERIFY(editor()->nodeScenePos(QStringLiteral("rotate")) != editor()->nodeScenePos(QStringLiteral("split")));

        const Document& d = doc();
        QCOMPARE(d.inputsOf("sphere", "layers").size(), std::size_t{1});
        QCOMPARE(d.inputsOf("sphere", "layers").front().fromNode, std::string("split"));
        QCOMPARE(d.inputsOf("split", "layer").front().fromNode, std::string("rotate"));
        QCOMPARE(d.inputsOf("rotate", "layer").front().fromNode, std::string("ring"));
        QCOMPARE(*layerSourceOf(d, "split"), std::string("ring"));
        QVERIFY(isLayerOperation(*d.typeOf("rotate")) && isLayerOperation(*d.typeOf("split")));
        // The pivots: the centre of the rectangle around the ring's control points.
        for (const char* op : {"rotate", "split"}) {
            QVERIFY(std::abs(d.channelValue(op, "pivot_u", 1.0) - 0.5) < 1e-9);
            QVERIFY(std::abs(d.channelValue(op, "pivot_v", 1.0) - 0.64) < 1e-9);
        }
        // Evaluated: the ring's layer with its two operations, in chain order.
        const Evaluated ev = session()->evaluateNow();
        QCOMPARE(ev.sphere.layers.size(), std::size_t{1});
        const auto& ops = ev.sphere.layers.front().ops;
        QCOMPARE(ops.size(), std::size_t{2});
        QVERIFY(ops[0].kind == LayerOpKind::Rotate && ops[0].node == "rotate");
        QVERIFY(ops[1].kind == LayerOpKind::Split && ops[1].node == "split");
    }

    // Step 2: the angle in the inspector; the gap keyed 0 at frame 1 and 0.05 at frame 24
    // with the key button.
    void setsTheAngleAndKeysTheGap() {
        QVERIFY2(doc().findNode("split"), "needs the step before");
        clickNode(QStringLiteral("rotate"));
        QVERIFY(!QTest::currentTestFailed());
        QCOMPARE(inspector()->targetNode(), QStringLiteral("rotate"));
        auto* angle = widget<QDoubleSpinBox>(QStringLiteral("spin_rotate.angle"));
        QVERIFY(angle);
        QCOMPARE(angle->value(), 0.0);
        const QImage unturned = frame();
        angle->setValue(kAngle);
        QCOMPARE(std::get<double>(*doc().param("rotate", "angle")), kAngle);
        QVERIFY(differingPixels(unturned, frame()) > 50);   // the turn shows at once

        clickNode(QStringLiteral("split"));
        QVERIFY(!QTest::currentTestFailed());
        const QString key = QStringLiteral("key_split.gap");
        session()->setCurrentFrame(1.0);
        QCOMPARE(widget<QToolButton>(key)->property("keyState").toString(), QStringLiteral("none"));
        QTest::mouseClick(widget<QToolButton>(key), Qt::LeftButton);
        QCOMPARE(widget<QToolButton>(key)->property("keyState").toString(), QStringLiteral("keyed"));

        session()->setCurrentFrame(kLastFrame);
        QCOMPARE(widget<QToolButton>(key)->property("keyState").toString(), QStringLiteral("animated"));
        widget<QDoubleSpinBox>(QStringLiteral("spin_split.gap"))->setValue(kGap);
        QCOMPARE(widget<QToolButton>(key)->property("keyState").toString(), QStringLiteral("changed"));
        QTest::mouseClick(widget<QToolButton>(key), Qt::LeftButton);
        QCOMPARE(widget<QToolButton>(key)->property("keyState").toString(), QStringLiteral("keyed"));
        QVERIFY(session()->pendingValues().empty());

        const Curve* c = doc().curve("split", "gap");
        QVERIFY(c);
        QCOMPARE(c->size(), std::size_t{2});
        QCOMPARE(c->key(0).time, 1.0);
        QCOMPARE(c->key(0).value, 0.0);
        QCOMPARE(c->key(1).time, double(kLastFrame));
        QCOMPARE(c->key(1).value, kGap);
        QVERIFY(!doc().curve("rotate", "angle"));   // the angle stays a static value
        const double mid = doc().channelValue("split", "gap", 12.0);
        QVERIFY(mid > 0.0 && mid < kGap);
        session()->setCurrentFrame(1.0);
    }

    // Step 3: on the hair while orbiting. The highlight follows the view (the default), so
    // another orbit position moves it; at frame 24 the gap changes the picture; back where
    // it started, the same picture.
    void showsOnTheHairWhileOrbiting() {
        QVERIFY2(doc().curve("split", "gap"), "needs the step before");
        QTRY_VERIFY(preview()->hasRenderer() || !preview()->rendererError().isEmpty());
        QVERIFY2(preview()->hasRenderer(), qPrintable(preview()->rendererError()));
        QVERIFY(preview()->followsView());
        session()->setCurrentFrame(1.0);
        orbitTo(40.0);
        const QImage a1 = frame();
        QVERIFY2(preview()->readout().contains(QStringLiteral("ring  du  0.11")), qPrintable(preview()->readout()));
        orbitTo(-30.0);
        const QImage b1 = frame();
        QVERIFY2(preview()->readout().contains(QStringLiteral("ring  du -0.083")), qPrintable(preview()->readout()));
        // The same view with the shot camera driving the highlight: only the highlight differs.
        preview()->setFollowsView(false);
        const QImage b1shot = frame();
        preview()->setFollowsView(true);
        session()->setCurrentFrame(kLastFrame);
        const QImage b24 = frame();
        orbitTo(40.0);
        const QImage a24 = frame();
        session()->setCurrentFrame(1.0);
        const QImage again = frame();
        QVERIFY(!a1.isNull() && a1.width() > 0);

        const int byView1 = differingPixels(a1, b1), byView24 = differingPixels(a24, b24);
        const int byEye = differingPixels(b1, b1shot);
        const int byGapA = differingPixels(a1, a24), byGapB = differingPixels(b1, b24);
        qInfo("preview %dx%d: orbiting changes %d / %d pixels (frame 1 / 24), of which the highlight following the "
              "view %d; the gap %d / %d (azimuth 40 / -30)",
              a1.width(), a1.height(), byView1, byView24, byEye, byGapA, byGapB);
        QVERIFY2(byView1 > 100 && byView24 > 100, "orbiting changes the view");
        QVERIFY2(byEye > 50, "the highlight follows the view");
        QVERIFY2(byGapA > 50 && byGapB > 50, "the split's gap at frame 24 changes the highlight");
        QCOMPARE(differingPixels(a1, again), 0);
    }

    // Step 4: File ▸ Export bakes frames 1, 12 and 24 of the saved document; `glint bake`
    // on the saved preset with the same options writes the same files with the same bytes.
    void exportEqualsTheCliBake() {
        QVERIFY2(doc().curve("split", "gap"), "needs the steps before");
        const fs::path preset = tmp("walkthrough.json");
        QVERIFY(window_->saveTo(test::qpath(preset)));   // File ▸ Save As, without its file dialog
        QVERIFY(!session()->isModified());
        QCOMPARE(presetToJson(loadPreset(preset)), presetToJson(doc()));

        QAction* exportAction = nullptr;
        for (QAction* a : window_->menuBar()->findChildren<QAction*>())
            if (a->text() == QStringLiteral("&Export…")) exportAction = a;
        QVERIFY(exportAction);
        exportAction->trigger();
        ui::ExportDialog* dlg = window_->exportDialog();
        QTRY_VERIFY(dlg->isVisible());

        const fs::path studioDir = tmp("studio"), cliDir = tmp("cli");
        auto* frames = dlg->findChild<QLineEdit*>(QStringLiteral("frames"));
        auto* size = dlg->findChild<QSpinBox*>(QStringLiteral("size"));
        auto* folder = dlg->findChild<QLineEdit*>(QStringLiteral("folder"));
        auto* pattern = dlg->findChild<QLineEdit*>(QStringLiteral("pattern"));
        auto* latlong = dlg->findChild<QLineEdit*>(QStringLiteral("latlong"));
        auto* bake = dlg->findChild<QPushButton*>(QStringLiteral("bakeButton"));
        QVERIFY(frames && size && folder && pattern && latlong && bake);
        frames->clear();
        QTest::keyClicks(frames, QStringLiteral("1,12,24"));
        size->setValue(32);
        folder->clear();
        QTest::keyClicks(folder, test::qpath(studioDir));
        latlong->clear();
        QTest::keyClicks(latlong, QStringLiteral("angel_ring_ll.####.exr"));
        QCOMPARE(pattern->text(), QStringLiteral("angel_ring_{face}.####.png"));   // the default for the sample
        QVERIFY(dlg->bakesSavedFile());
        QCOMPARE(dlg->bakePresetPath(), test::qpath(preset));
        QVERIFY2(dlg->commandLine().contains(QStringLiteral("--frames 1,12,24 --size 32")), qPrintable(dlg->commandLine()));

        QSignalSpy finished(dlg, &ui::ExportDialog::bakeFinished);
        QTest::mouseClick(bake, Qt::LeftButton);
        dlg->wait();
        QTRY_COMPARE(finished.count(), 1);
        QVERIFY2(finished.at(0).at(0).toBool(), qPrintable(dlg->lastError()));
        QCOMPARE(finished.at(0).at(1).toBool(), false);
        dlg->hide();

        QCOMPARE(cli({QStringLiteral("bake"), test::qpath(preset), QStringLiteral("--frames"), QStringLiteral("1,12,24"),
                      QStringLiteral("--size"), QStringLiteral("32"), QStringLiteral("--out"),
                      test::qpath(cliDir / "angel_ring_{face}.####.png"), QStringLiteral("--latlong"),
                      test::qpath(cliDir / "angel_ring_ll.####.exr"), QStringLiteral("--progress"), QStringLiteral("none"),
                      QStringLiteral("-q"), QStringLiteral("--asset-path"), test::qpath(test::resourceDir())}),
                 0);

        const auto studio = listing(studioDir), reference = listing(cliDir);
        QCOMPARE(studio.size(), std::size_t{3 * 7});   // 6 faces and a lat-long per frame
        QVERIFY(studio == reference);
        QCOMPARE(static_cast<std::size_t>(dlg->writtenFiles().size()), studio.size());
        for (const std::string& f : studio)
            if (bytes(studioDir / f) != bytes(cliDir / f)) QFAIL(("the Studio's file differs from the CLI's: " + f).c_str());
        // The bake has the keyed gap: frame 24's faces show another picture than frame 1's.
        int changedFaces = 0;
        for (const char* face : {"px", "nx", "py", "ny", "pz", "nz"}) {
            const auto file = [&](const char* f) {
                return QImage(test::qpath(studioDir / ("angel_ring_" + std::string(face) + "." + f + ".png")));
            };
            const QImage first = file("0001"), last = file("0024");
            QVERIFY(!first.isNull() && first.size() == QSize(32, 32));
            if (differingPixels(first, last) > 0) ++changedFaces;
        }
        QVERIFY(changedFaces > 0);
    }
};

GLINT_GUI_TEST_MAIN(WalkthroughOperationsTest)
#include "test_walkthrough_operations.moc"
