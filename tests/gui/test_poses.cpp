// The Pose tool and Fit (issue 28; docs/studio.md, "Poses and Fit"): a drag on the ring
// in the 3D view moves it under the cursor and records a pose, one undo step; the
// walkthrough orbits to three views, drags the ring to where it should be at each, fits,
// sees the ring pass through the three poses, bakes from the Studio and gets the same
// files from `glint bake` of the saved preset, and `glint fit` of that preset agrees.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include <QAction>
#include <QProcess>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableWidget>
#include <QtTest>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "glint/bake/layer_ops.hpp"
#include "glint/graph/bake_job.hpp"
#include "glint/graph/pose_fit.hpp"
#include "glint/graph/preset.hpp"
#include "glint/ui/dialogs/export_dialog.hpp"
#include "glint/ui/document/document_session.hpp"
#include "glint/ui/inspector/inspector.hpp"
#include "glint/ui/inspector/pose_panel.hpp"
#include "glint/ui/preview/preview_widget.hpp"
#include "gui_test_support.hpp"

namespace fs = std::filesystem;
using glint::Document;
using glint::ui::PreviewTool;

namespace {

std::string bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

std::set<std::string> listing(const fs::path& dir) {
    std::set<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
    return out;
}

// The canvas point of the surface under a widget position (no layer needed).
glm::dvec2 uvAt(glint::ui::PreviewWidget* pv, const QPointF& at) {
    const auto pick = pv->pickAt(at);
    return pick ? pick->uv : glm::dvec2(-1.0);
}

double canvasDistance(const glm::dvec2& a, const glm::dvec2& b) {
    const double du = a.x - b.x - std::floor(a.x - b.x + 0.5);
    return std::hypot(du, a.y - b.y);
}

}  // namespace

class PosesTest : public QObject {
    Q_OBJECT

    std::unique_ptr<glint::ui::MainWindow> window_;
    glint::ui::DocumentSession* session() { return window_->session(); }
    glint::ui::PreviewWidget* preview() { return window_->preview(); }

    // The middle of the ring as the frame draws it (its brightest pixels in the
    // highlight-only view), checked to be on the ring by the pick.
    QPoint ringPixel() {
        const glint::render::DebugView was = preview()->settings().view;
        preview()->settings().view = glint::render::DebugView::HighlightOnly;
        const QImage img = preview()->grabFramebuffer();
        preview()->settings().view = was;
        const double sx = static_cast<double>(img.width()) / preview()->width();
        double x = 0.0, y = 0.0;
        int n = 0;
        for (int r = 0; r < img.height(); r += 2)
            for (int c = 0; c < img.width(); c += 2)
                if (qGray(img.pixel(c, r)) > 150) {
                    x += c;
                    y += r;
                    ++n;
                }
        if (n == 0) return {-1, -1};
        QPoint centre(static_cast<int>(x / n / sx), static_cast<int>(y / n / sx));
        // The centroid of a thin ring may fall between its bands: the nearest pixel the pick calls the ring.
        for (int radius = 0; radius < 40; radius += 2)
            for (int dy = -radius; dy <= radius; dy += 2)
                for (int dx = -radius; dx <= radius; dx += 2) {
                    if (std::max(std::abs(dx), std::abs(dy)) != radius) continue;
                    const auto pick = preview()->pickAt(centre + QPoint(dx, dy));
                    if (pick && pick->layer && pick->layer->name == "ring") return centre + QPoint(dx, dy);
                }
        return {-1, -1};
    }

    // The widget position whose surface point has canvas point `target` (Newton steps on
    // the pick's uv), rounded to a pixel as a mouse is; from `start`.
    QPoint pixelFor(const glm::dvec2& target, QPoint start) {
        QPointF p = start;
        for (int i = 0; i < 12; ++i) {
            const glm::dvec2 a = uvAt(preview(), p), bx = uvAt(preview(), p + QPointF(2, 0)), by = uvAt(preview(), p + QPointF(0, 2));
            glm::dvec2 d = target - a;
            d.x -= std::floor(d.x + 0.5);
            glm::dvec2 jx = (bx - a) / 2.0, jy = (by - a) / 2.0;
            jx.x -= std::floor(jx.x + 0.5);
            jy.x -= std::floor(jy.x + 0.5);
            const double det = jx.x * jy.y - jx.y * jy.x;
            if (std::fabs(det) < 1e-12) break;
            const QPointF step((d.x * jy.y - d.y * jy.x) / det, (jx.x * d.y - jx.y * d.x) / det);
            p += QPointF(std::clamp(step.x(), -40.0, 40.0), std::clamp(step.y(), -40.0, 40.0));
        }
        return p.toPoint();
    }

    void drag(const QPoint& from, const QPoint& to) {
        QTest::mousePress(preview(), Qt::LeftButton, {}, from);
        for (int k = 1; k <= 4; ++k) {
            const QPointF at = from + (to - from) * (k / 4.0);
            QMouseEvent move(QEvent::MouseMove, at, preview()->mapToGlobal(at), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
            QApplication::sendEvent(preview(), &move);
        }
        QTest::mouseRelease(preview(), Qt::LeftButton, {}, to);
    }

    void orbitTo(double azimuth, double elevation) {
        auto o = preview()->orbit();
        o.azimuth = azimuth;
        o.elevation = elevation;
        preview()->setOrbit(o);
        preview()->grabFramebuffer();
    }

private slots:
    void init() {
        window_ = glint::test::makeWindow();
        window_->resize(1280, 800);
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        QVERIFY(window_->loadSample());
        preview()->settings().samples = 1;
        preview()->settings().lookup = glint::render::HighlightLookup::Direct;
        QTRY_VERIFY(preview()->hasRenderer() || !preview()->rendererError().isEmpty());
        QVERIFY2(preview()->hasRenderer(), qPrintable(preview()->rendererError()));
        session()->setCurrentNode(QStringLiteral("ring"));
        orbitTo(20.0, 10.0);
    }
    void cleanup() { window_.reset(); }

    // P toggles the tool; a drag on the ring shows it under the cursor while it goes on
    // (the document untouched), records one pose on release (one undo step), and Escape
    // during a drag records nothing.
    void dragMovesTheRingAndRecordsOnePose() {
        preview()->setFocus();
        QTest::keyClick(preview(), Qt::Key_P);
        QCOMPARE(preview()->tool(), PreviewTool::Pose);
        QVERIFY(window_->previewPanel()->poseAction()->isChecked());
        const QPoint from = ringPixel();
        QVERIFY(from.x() >= 0);
        const auto grabbed = preview()->pickAt(from);
        QVERIFY(grabbed && grabbed->layer);
        const Document before = session()->document();
        const int steps = session()->undoStack()->count();
        const QPoint to = from + QPoint(6, 18);
        QTest::mousePress(preview(), Qt::LeftButton, {}, from);
        QMouseEvent move(QEvent::MouseMove, QPointF(to), preview()->mapToGlobal(QPointF(to)), Qt::NoButton, Qt::LeftButton,
                         Qt::NoModifier);
        QApplication::sendEvent(preview(), &move);
        QVERIFY(session()->poseDrag().has_value());
        QVERIFY(session()->document() == before);   // only shown, not edited, while dragging
        // The ring, shown moved, is under the cursor: the grabbed spot is there.
        const auto under = preview()->pickAt(to);
        QVERIFY2(under && under->layer && under->layer->name == "ring", "the ring is not under the cursor");
        QVERIFY(canvasDistance(under->layer->anchor, grabbed->layer->anchor) < 0.02);
        QTest::mouseRelease(preview(), Qt::LeftButton, {}, to);
        QVERIFY(!session()->poseDrag());
        QCOMPARE(session()->undoStack()->count(), steps + 1);
        const auto& poses = session()->document().findNode("ring")->poses;
        QCOMPARE(poses.size(), std::size_t{1});
        QVERIFY(canvasDistance(poses[0].anchor, grabbed->layer->anchor) < 1e-9);
        QVERIFY(canvasDistance(poses[0].target, uvAt(preview(), to)) < 1e-3);
        QVERIFY(poses[0].surface.has_value());
        QCOMPARE(preview()->poseMarkers().size(), std::size_t{1});
        QVERIFY(preview()->poseMarkers().front().residual > 0.01);   // not fitted yet
        session()->undoStack()->undo();
        QVERIFY(session()->document().findNode("ring")->poses.empty());
        session()->undoStack()->redo();
        QCOMPARE(session()->document().findNode("ring")->poses.size(), std::size_t{1});
        // Again from the same view: it takes the first one's place.
        drag(ringPixel(), ringPixel() + QPoint(0, -10));
        QCOMPARE(session()->document().findNode("ring")->poses.size(), std::size_t{1});
        // Escape during a drag: nothing recorded, nothing shown moved.
        const int now = session()->undoStack()->count();
        const QPoint at = ringPixel();
        QTest::mousePress(preview(), Qt::LeftButton, {}, at);
        QMouseEvent away(QEvent::MouseMove, QPointF(at + QPoint(20, 0)), preview()->mapToGlobal(QPointF(at + QPoint(20, 0))),
                         Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
        QApplication::sendEvent(preview(), &away);
        QTest::keyClick(preview(), Qt::Key_Escape);
        QTest::mouseRelease(preview(), Qt::LeftButton, {}, at + QPoint(20, 0));
        QCOMPARE(session()->undoStack()->count(), now);
        QVERIFY(!session()->poseDrag());
        // Off the highlight the Pose tool orbits.
        const double az = preview()->orbit().azimuth;
        drag(QPoint(5, preview()->height() - 5), QPoint(40, preview()->height() - 5));
        QVERIFY(preview()->orbit().azimuth != az);
        // One view is not enough: Fit says why and changes nothing.
        const Document one = session()->document();
        QVERIFY(!window_->fitCurrentLayer());
        QVERIFY(session()->document() == one);
    }

    // A character placed by a model transform (turned, moved, scaled unevenly): the drag
    // grabs the ring where it is drawn, and the pose's marker sits on its spot, in front.
    void posesOnAModelTransformedCharacter() {
        session()->edit(QStringLiteral("Place the model"), [](Document& d) {
            d.scene.model.translation = {0.4, -0.3, 0.2};
            d.scene.model.rotation = {0.0, 25.0, 0.0};
            d.scene.model.scale = {1.3, 0.8, 1.1};
        });
        preview()->setTool(PreviewTool::Pose);
        orbitTo(10.0, 8.0);
        const QPoint from = ringPixel();
        QVERIFY(from.x() >= 0);
        const auto grabbed = preview()->pickAt(from);
        QVERIFY2(grabbed && grabbed->layer && grabbed->layer->name == "ring", "no ring under its own pixels");
        drag(from, from + QPoint(4, 10));
        const auto& poses = session()->document().findNode("ring")->poses;
        QCOMPARE(poses.size(), std::size_t{1});
        preview()->grabFramebuffer();
        QCOMPARE(preview()->poseMarkers().size(), std::size_t{1});
        const auto marker = preview()->poseMarkers().front();
        const auto at = preview()->project(*poses[0].surface);
        QVERIFY(at);
        QVERIFY(std::hypot(marker.at.x() - at->x(), marker.at.y() - at->y()) < 0.5);
        QVERIFY2(!marker.hidden, "the marker of a spot on the visible hair is drawn as hidden");
    }

    // The walkthrough: three views, the ring dragged to where weights (0.6, 0.3, 0.7, 0.2)
    // would put it at each; Fit finds those weights, keys nothing, and at each pose's view
    // the ring is at the pose; the Studio's bake of the saved preset equals `glint bake`'s,
    // and `glint fit` of it gives the Studio's weights.
    void walkthroughPosesFitBake() {
        preview()->setTool(PreviewTool::Pose);
        const std::array<double, 4> wanted{0.6, 0.3, 0.7, 0.2};
        struct View {
            double az, el;
        };
        for (const View v : {View{-35.0, 12.0}, View{15.0, -4.0}, View{50.0, 22.0}}) {
            orbitTo(v.az, v.el);
            const QPoint from = ringPixel();
            QVERIFY2(from.x() >= 0, qPrintable(QStringLiteral("no ring at %1, %2").arg(v.az).arg(v.el)));
            const auto grabbed = preview()->pickAt(from);
            // Where the wanted weights put the grabbed spot from this view.
            const auto ev = session()->displayed();
            glint::MotionParams m = ev->sphere.layers.front().motion;
            m.alphaView = wanted[0];
            m.alphaLight = wanted[1];
            m.betaView = wanted[2];
            m.betaLight = wanted[3];
            const glint::Offset s = glint::computeOffset(m, ev->scene.eye, ev->scene.light, ev->sphere.origin);
            const glm::dvec2 target = grabbed->layer->anchor + glm::dvec2(s.du, s.dv);
            const QPoint to = pixelFor(target, from);
            QVERIFY2(canvasDistance(uvAt(preview(), to), target) < 0.01, "the wanted place is not on the hair in view");
            drag(from, to);
        }
        const auto& poses = session()->document().findNode("ring")->poses;
        QCOMPARE(poses.size(), std::size_t{3});
        QCOMPARE(preview()->poseMarkers().size(), std::size_t{3});

        // Fit, from the inspector's Poses section (the preview's Fit and Ctrl+Shift+F run the same).
        auto* panel = window_->inspector()->findChild<glint::ui::PosePanel*>();
        QVERIFY(panel);
        QCOMPARE(panel->table()->rowCount(), 3);
        auto* fit = panel->findChild<QPushButton*>(QStringLiteral("fitPoses"));
        QVERIFY(fit && fit->isEnabled());
        const int steps = session()->undoStack()->count();
        QTest::mouseClick(fit, Qt::LeftButton);
        QCOMPARE(session()->undoStack()->count(), steps + 1);
        const Document& d = session()->document();
        const std::array<double, 4> got{d.channelValue("ring", "alpha_view", 1.0), d.channelValue("ring", "alpha_light", 1.0),
                                        d.channelValue("ring", "beta_view", 1.0), d.channelValue("ring", "beta_light", 1.0)};
        for (std::size_t i = 0; i < 4; ++i)
            QVERIFY2(std::fabs(got[i] - wanted[i]) < 0.03, qPrintable(QStringLiteral("weight %1: %2, posed with %3")
                                                                          .arg(i).arg(got[i]).arg(wanted[i])));
        QVERIFY(d.findNode("ring")->animation.empty());   // keys nothing
        const QString report = session()->fitReport(QStringLiteral("ring"));
        QVERIFY2(report.contains(QStringLiteral("α_v 1.000 → 0.6")), qPrintable(report));
        // The ring passes through every pose: at each pose's view its spot is within a
        // pixel's worth of the pose, and the marker there sits on the ring.
        const auto residuals = glint::poseResiduals(session()->displayedDocument(), "ring", session()->evalContext());
        for (const auto& r : residuals) QVERIFY2(r.distance < 0.01, qPrintable(QString::number(r.distance)));
        for (std::size_t i = 0; i < poses.size(); ++i) {
            session()->requestViewFrom(poses[i].eye);   // the table's View
            preview()->grabFramebuffer();
            const auto marker = preview()->poseMarkers().at(i);
            QVERIFY(!marker.hidden);
            QVERIFY(marker.residual < 0.01);
            bool onRing = false;
            for (const QPoint d2 : {QPoint(0, 0), QPoint(2, 0), QPoint(-2, 0), QPoint(0, 2), QPoint(0, -2)}) {
                const auto pick = preview()->pickAt(marker.at + d2);
                onRing = onRing || (pick && pick->layer && pick->layer->name == "ring");
            }
            QVERIFY2(onRing, qPrintable(QStringLiteral("pose %1: the ring is not at its marker").arg(i + 1)));
        }
        // Orbited (the document unchanged; with Follows view off nothing else changes either)
        // and in a resized view, the markers follow the hair.
        int turn = 0;
        for (const QSize size : {QSize(0, 0), QSize(0, 0), QSize(-120, -60)}) {
            if (!size.isNull()) window_->resize(window_->size() + size);
            preview()->setFollowsView(turn == 0);
            orbitTo(-20.0 + 10.0 * turn++, 8.0);
            QApplication::processEvents();
            preview()->grabFramebuffer();
            for (std::size_t i = 0; i < poses.size(); ++i) {
                const auto at = preview()->project(*poses[i].surface);
                QVERIFY(at);
                const QPointF off = preview()->poseMarkers().at(i).at - *at;
                QVERIFY2(std::hypot(off.x(), off.y()) < 0.5,
                         qPrintable(QStringLiteral("pose %1's marker is %2 px from its spot").arg(i + 1).arg(std::hypot(off.x(), off.y()))));
            }
        }

        // Saved, baked by the Studio and by the command line: the same files.
        const fs::path dir = glint::test::scratchDir("poses_walkthrough");
        const fs::path preset = dir / "posed.json";
        QVERIFY(window_->saveTo(glint::test::qpath(preset)));
        QCOMPARE(glint::loadPreset(preset).findNode("ring")->poses.size(), std::size_t{3});
        glint::BakeJob job;
        job.size = 24;
        job.frames = {1};
        auto* dlg = window_->exportDialog();
        dlg->setJob(job, glint::test::qpath(dir / "studio"), QStringLiteral("ring_{face}.####.png"));
        QSignalSpy finished(dlg, &glint::ui::ExportDialog::bakeFinished);
        QVERIFY(dlg->start());
        dlg->wait();
        QTRY_COMPARE(finished.count(), 1);
        QVERIFY2(finished.at(0).at(0).toBool(), qPrintable(dlg->lastError()));
        const QString assets = glint::test::qpath(glint::test::resourceDir());
        QProcess bake;
        bake.start(glint::test::cliPath(), {QStringLiteral("bake"), glint::test::qpath(preset), QStringLiteral("--size"),
                                            QStringLiteral("24"), QStringLiteral("--frame"), QStringLiteral("1"),
                                            QStringLiteral("--out"), glint::test::qpath(dir / "cli" / "ring_{face}.####.png"),
                                            QStringLiteral("--asset-path"), assets, QStringLiteral("-q")});
        QVERIFY(bake.waitForFinished(60000));
        QVERIFY2(bake.exitCode() == 0, bake.readAllStandardError().constData());
        QCOMPARE(listing(dir / "studio"), listing(dir / "cli"));
        for (const std::string& f : listing(dir / "cli")) QVERIFY2(bytes(dir / "studio" / f) == bytes(dir / "cli" / f), f.c_str());
        // glint fit of the saved preset: the weights are already the fit's (fitted again, they stay).
        QProcess refit;
        refit.start(glint::test::cliPath(), {QStringLiteral("fit"), glint::test::qpath(preset), QStringLiteral("--layer"),
                                             QStringLiteral("ring"), QStringLiteral("--json"), QStringLiteral("--asset-path"), assets});
        QVERIFY(refit.waitForFinished(60000));
        QVERIFY2(refit.exitCode() == 0, refit.readAllStandardError().constData());
        const auto j = nlohmann::json::parse(refit.readAllStandardOutput().toStdString());
        for (std::size_t i = 0; i < 4; ++i)
            QVERIFY(std::fabs(j.at("weights").at(glint::kMotionWeightParams[i]).get<double>() - got[i]) < 1e-6);
    }
};

GLINT_GUI_TEST_MAIN(PosesTest)
#include "test_poses.moc"
