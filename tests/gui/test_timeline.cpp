// The timeline (issue 6): I sets keys, key markers move and delete, transport (play,
// loop, step, jump), frame rate and range as undoable edits, and scrubbing to a frame
// gives the same bake as the glint CLI at that frame.
#include <filesystem>

#include <QDir>
#include <QDoubleSpinBox>
#include <QProcess>
#include <QSpinBox>
#include <QTest>

#include "glint/bake/baker.hpp"
#include "glint/graph/preset.hpp"
#include "glint/io/image.hpp"
#include "glint/math/cube.hpp"
#include "glint/ui/document_session.hpp"
#include "glint/ui/timeline.hpp"
#include "test_node_editor_support.hpp"

using namespace glint;
using glint::ui::DocumentSession;
using glint::ui::Timeline;

namespace {

struct Fixture {
    DocumentSession session;
    Timeline timeline{session};

    explicit Fixture(Document doc) {
        session.reset(std::move(doc), {});
        timeline.resize(1000, 90);
        timeline.show();
        QVERIFY(QTest::qWaitForWindowExposed(&timeline));
    }
    QWidget* ruler() const { return timeline.ruler(); }
    QPoint frameX(double frame) const {
        return {static_cast<int>(std::lround(timeline.ruler()->xOfFrame(frame))), 20};
    }
};

// Two layers, the ring's alpha_view keyed 0 -> 1 over frames 1..24 and the camera moving
// sideways, range 1..24.
Document animatedDocument() {
    Document d = test::twoLayerDocument();
    d.connect({"rim", "layer", "sphere", "layers"});
    d.setKey("ring", "alpha_view", 1.0, 0.0);
    d.setKey("ring", "alpha_view", 24.0, 1.0);
    d.setKey(kSceneOwner, "camera.eye.x", 1.0, -3.0);
    d.setKey(kSceneOwner, "camera.eye.x", 24.0, 3.0);
    d.setFrameRange(FrameRange{1, 24});
    return d;
}

}  // namespace

class TestTimeline : public QObject {
    Q_OBJECT
private slots:
    void setKeyCreatesCurveKeys();
    void setKeyOnAnAnimatedNodeKeysItsCurves();
    void dragsAndDeletesKeyMarkers();
    void playsLoopsStepsAndJumps();
    void frameRateAndRangeAreUndoableEdits();
    void scrubbedFrameBakesLikeTheCli();
};

void TestTimeline::setKeyCreatesCurveKeys() {
    Fixture f{test::twoLayerDocument()};
    const Document before = f.session.document();
    f.session.setCurrentNode(QStringLiteral("ring"));
    f.timeline.scrubTo(5.0);
    f.ruler()->setFocus();
    QTest::keyClick(f.ruler(), Qt::Key_I);

    const Document& d = f.session.document();
    const Curve* alpha = d.curve("ring", "alpha_view");
    QVERIFY(alpha != nullptr);
    QCOMPARE(alpha->size(), std::size_t{1});
    QCOMPARE(alpha->key(0).time, 5.0);
    QCOMPARE(alpha->key(0).value, 1.0);
    QVERIFY(d.curve("ring", "beta_view") != nullptr);
    QVERIFY(d.curve("ring", "dv_max") != nullptr);
    QVERIFY(d.curve("ring", "color.r") == nullptr);   // only the number parameters
    QVERIFY(d.curves("rim").empty());                  // only the current node
    QCOMPARE(f.session.undoStack()->count(), 1);       // one undo step
    QCOMPARE(f.timeline.keyTimes(), std::vector<double>{5.0});

    f.session.undoStack()->undo();
    QVERIFY(f.session.document() == before);
}

void TestTimeline::setKeyOnAnAnimatedNodeKeysItsCurves() {
    Document doc = test::twoLayerDocument();
    doc.setKey("ring", "alpha_view", 1.0, 0.25);
    doc.setKey("ring", "alpha_view", 20.0, 0.75);
    Fixture f{doc};
    f.session.setCurrentNode(QStringLiteral("ring"));
    f.timeline.scrubTo(10.0);
    const double expected = f.session.document().channelValue("ring", "alpha_view", 10.0);
    QCOMPARE(f.timeline.setKey(), 1);
    const Curve* alpha = f.session.document().curve("ring", "alpha_view");
    QCOMPARE(alpha->size(), std::size_t{3});
    QCOMPARE(alpha->key(1).time, 10.0);
    QCOMPARE(alpha->key(1).value, expected);
    QCOMPARE(f.session.document().curves("ring").size(), std::size_t{1});

    // Without a current node the scene is keyed (its animated channels).
    f.session.setCurrentNode({});
    QCOMPARE(f.timeline.keyOwner(), std::string());
    QVERIFY(f.timeline.setKey() > 0);
    QVERIFY(!f.session.document().curves(kSceneOwner).empty());
}

void TestTimeline::dragsAndDeletesKeyMarkers() {
    Fixture f{animatedDocument()};
    const Document before = f.session.document();
    f.session.setCurrentNode(QStringLiteral("ring"));
    QCOMPARE(f.timeline.keyTimes(), (std::vector<double>{1.0, 24.0}));

    // Drag the marker at 24 to frame 20: one undo step.
    const int count = f.session.undoStack()->count();
    test::drag(f.ruler(), f.timeline.ruler()->keyMarkerPos(24.0), f.timeline.ruler()->keyMarkerPos(20.0));
    QCOMPARE(f.timeline.keyTimes(), (std::vector<double>{1.0, 20.0}));
    QCOMPARE(f.session.document().curve("ring", "alpha_view")->key(1).value, 1.0);
    QCOMPARE(f.session.undoStack()->count(), count + 1);
    // Scene keys are not the ring's: they stay.
    QCOMPARE(f.session.document().curve(kSceneOwner, "camera.eye.x")->key(1).time, 24.0);
    const Document moved = f.session.document();

    // A key can't land on another one.
    QVERIFY(!f.timeline.moveKeys({20.0}, -19.0));
    QVERIFY(f.session.document() == moved);

    // Click the marker at 1 and delete it.
    test::click(f.ruler(), f.timeline.ruler()->keyMarkerPos(1.0));
    QCOMPARE(f.timeline.selectedKeyTimes(), std::set<double>{1.0});
    QTest::keyClick(f.ruler(), Qt::Key_Delete);
    QCOMPARE(f.timeline.keyTimes(), std::vector<double>{20.0});

    f.session.undoStack()->undo();
    QVERIFY(f.session.document() == moved);
    f.session.undoStack()->undo();
    QVERIFY(f.session.document() == before);
}

void TestTimeline::playsLoopsStepsAndJumps() {
    Fixture f{animatedDocument()};   // 24 fps, frames 1..24
    f.timeline.jumpToStart();
    QCOMPARE(f.session.currentFrame(), 1.0);
    f.timeline.setLoop(false);
    f.timeline.play();
    QVERIFY(f.timeline.isPlaying());
    f.timeline.advance(0.5);   // 12 frames
    QCOMPARE(f.session.currentFrame(), 13.0);
    f.timeline.advance(0.25);
    QCOMPARE(f.session.currentFrame(), 19.0);
    f.timeline.advance(1.0);   // past the end: stops there
    QCOMPARE(f.session.currentFrame(), 24.0);
    QVERIFY(!f.timeline.isPlaying());

    f.timeline.setLoop(true);
    f.timeline.play();
    f.timeline.advance(1.0 / 24.0);   // frame 24 shows for one frame, then 1 again
    QCOMPARE(f.session.currentFrame(), 1.0);
    f.timeline.advance(1.5 / 24.0);
    QCOMPARE(f.session.currentFrame(), 2.5);   // fractional while playing
    f.timeline.pause();
    QVERIFY(!f.timeline.isPlaying());
    QCOMPARE(f.session.currentFrame(), 3.0);   // paused on a whole frame (2.5 rounds up)

    // Real time: the play timer moves the frame on.
    f.timeline.jumpToStart();
    f.timeline.play();
    QTRY_VERIFY(f.session.currentFrame() > 1.0);
    f.timeline.togglePlay();
    QVERIFY(!f.timeline.isPlaying());

    f.timeline.jumpToEnd();
    QCOMPARE(f.session.currentFrame(), 24.0);
    f.ruler()->setFocus();
    QTest::keyClick(f.ruler(), Qt::Key_Left);
    QCOMPARE(f.session.currentFrame(), 23.0);
    f.timeline.stepForward();
    QCOMPARE(f.session.currentFrame(), 24.0);
    QTest::keyClick(f.ruler(), Qt::Key_Home);
    QCOMPARE(f.session.currentFrame(), 1.0);
    QCOMPARE(f.session.undoStack()->count(), 0);   // time is not an edit
}

void TestTimeline::frameRateAndRangeAreUndoableEdits() {
    Fixture f{animatedDocument()};
    const Document before = f.session.document();
    auto* fps = f.timeline.findChild<QDoubleSpinBox*>(QStringLiteral("timelineFps"));
    auto* start = f.timeline.findChild<QSpinBox*>(QStringLiteral("timelineStart"));
    auto* end = f.timeline.findChild<QSpinBox*>(QStringLiteral("timelineEnd"));
    QVERIFY(fps && start && end);
    QCOMPARE(fps->value(), 24.0);
    QCOMPARE(end->value(), 24);
    fps->setValue(30.0);
    QCOMPARE(f.session.document().fps(), 30.0);
    end->setValue(48);
    QCOMPARE(f.session.document().frameRange(), (FrameRange{1, 48}));
    start->setValue(60);   // past the end: the end follows
    QCOMPARE(f.session.document().frameRange(), (FrameRange{60, 60}));
    QVERIFY(!f.timeline.setFrameRange(10, 5));
    QVERIFY(!f.timeline.setFps(-1.0));
    QCOMPARE(f.session.document().fps(), 30.0);

    f.session.undoStack()->undo();
    QCOMPARE(start->value(), 1);   // the widgets follow undo
    f.session.undoStack()->undo();
    f.session.undoStack()->undo();
    QVERIFY(f.session.document() == before);
    QCOMPARE(fps->value(), 24.0);
}

void TestTimeline::scrubbedFrameBakesLikeTheCli() {
    Fixture f{animatedDocument()};
    const QString dir = QStringLiteral(GLINT_GUI_SCRATCH_DIR) + QStringLiteral("/scrub");
    QDir(dir).removeRecursively();
    QVERIFY(QDir().mkpath(dir));
    const std::filesystem::path preset = (dir + QStringLiteral("/shot.json")).toStdString();
    savePreset(f.session.document(), preset);

    // Scrub with the mouse: press at frame 3, drag to frame 12.
    test::drag(f.ruler(), f.frameX(3.0), f.frameX(12.0));
    QCOMPARE(f.session.currentFrame(), 12.0);
    const int size = 24;
    const Evaluated ev = f.session.evaluateNow();
    QCOMPARE(ev.frame, 12.0);
    Baker baker(BakeOptions{1, 0});
    const CubeMapImage cube = baker.bakeCube(ev.sphere, ev.scene, size);

    QProcess cli;
    cli.setProcessChannelMode(QProcess::MergedChannels);
    cli.start(QStringLiteral(GLINT_CLI_PATH),
              {QStringLiteral("bake"), QString::fromStdString(preset.string()), QStringLiteral("--size"),
               QString::number(size), QStringLiteral("--frames"), QStringLiteral("12"), QStringLiteral("--format"),
               QStringLiteral("exr"), QStringLiteral("--depth"), QStringLiteral("float"), QStringLiteral("--threads"),
               QStringLiteral("1"), QStringLiteral("--out"), dir + QStringLiteral("/cli_{face}.####.exr")});
    QVERIFY(cli.waitForFinished(-1));
    QVERIFY2(cli.exitCode() == 0, cli.readAll().constData());

    float alpha = 0.0f;
    for (const CubeFace face : kCubeFaces) {
        const QString file = dir + QStringLiteral("/cli_%1.0012.exr").arg(QString::fromLatin1(faceToken(face).data(), static_cast<qsizetype>(faceToken(face).size())));
        const StoredImage img = readStoredImage(file.toStdString());
        QCOMPARE(img.width, size);
        QCOMPARE(img.channels, 4);
        const RgbaImage mine = cube.face(face);
        QCOMPARE(img.pixels.size(), mine.rgba.size());
        for (std::size_t i = 0; i < mine.rgba.size(); ++i) {
            if (img.pixels[i] != mine.rgba[i]) QFAIL(qPrintable(QStringLiteral("%1: sample %2 differs").arg(file).arg(i)));
            if (i % 4 == 3) alpha += mine.rgba[i];
        }
    }
    QVERIFY(alpha > 1.0f);   // the frame has highlight in it

    // Another frame gives another picture: the comparison isn't vacuous.
    f.timeline.scrubTo(2.0);
    const Evaluated ev2 = f.session.evaluateNow();
    QVERIFY(baker.bakeCube(ev2.sphere, ev2.scene, size).rgba != cube.rgba);
}

QTEST_MAIN(TestTimeline)
#include "test_timeline.moc"
