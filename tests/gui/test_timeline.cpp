// The timeline (issue 6): I sets keys, key markers move and delete, transport (play,
// loop, step, jump), frame rate and range as undoable edits, and scrubbing to a frame
// gives the same bake as the glint CLI at that frame.
#include <filesystem>

#include <QContextMenuEvent>
#include <QDir>
#include <QFileInfo>
#include <QGraphicsView>
#include <QLineEdit>
#include <QDoubleSpinBox>
#include <QProcess>
#include <QSpinBox>
#include <QTest>

#include "glint/bake/baker.hpp"
#include "glint/graph/preset.hpp"
#include "glint/io/image.hpp"
#include "glint/math/cube.hpp"
#include "glint/ui/document/document_session.hpp"
#include "glint/ui/animation/curve_editor.hpp"
#include "glint/ui/node_editor/node_editor.hpp"
#include "glint/ui/animation/timeline.hpp"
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
    void buildsAnimatesPlaysAndBakesATwoLayerGraph();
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

    // A value changed in the inspector but not keyed yet is what I keys.
    f.timeline.scrubTo(15.0);
    f.session.setPendingValue("ring", "alpha_view", 0.125);
    QCOMPARE(f.timeline.setKey(), 1);
    const Curve* keyed = f.session.document().curve("ring", "alpha_view");
    QCOMPARE(keyed->size(), std::size_t{4});
    QCOMPARE(keyed->key(2).time, 15.0);
    QCOMPARE(keyed->key(2).value, 0.125);
    QVERIFY(f.session.pendingValues().empty());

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

// The "done when", with the three panels: a two-layer graph built in the node
// editor, gamma and alpha_view keyed over 48 frames with the timeline and the curve
// editor, scrubbed, played, saved and baked by the CLI.
void TestTimeline::buildsAnimatesPlaysAndBakesATwoLayerGraph() {
    DocumentSession session;
    QWidget window;
    window.resize(1200, 900);
    auto* nodes = new ui::NodeEditor(session, &window);
    auto* timeline = new Timeline(session, &window);
    auto* curves = new ui::CurveEditor(session, &window);
    nodes->setGeometry(0, 0, 1200, 380);
    timeline->setGeometry(0, 380, 1200, 90);
    curves->setGeometry(0, 470, 1200, 430);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QWidget* canvas = nodes->view()->viewport();

    // Four nodes from the search popup, placed across the canvas.
    auto add = [&](const char* search, QPoint at) {
        QContextMenuEvent menu(QContextMenuEvent::Mouse, at, canvas->mapToGlobal(at));
        QApplication::sendEvent(canvas, &menu);
        QTest::keyClicks(nodes->searchPopup()->searchField(), QString::fromLatin1(search));
        QTest::keyClick(nodes->searchPopup()->searchField(), Qt::Key_Return);
        return session.currentNode();
    };
    const QString ring = add("highlight", QPoint(200, 100));
    const QString rim = add("highlight", QPoint(200, 260));
    const QString sphere = add("sphere", QPoint(520, 180));
    const QString shade = add("toon", QPoint(820, 180));
    QCOMPARE(session.document().nodes().size(), std::size_t{4});
    // Wires, drawn with the mouse.
    auto wire = [&](const QString& from, const char* out, const QString& to, const char* in) {
        test::drag(canvas, nodes->portViewPos(from, QString::fromLatin1(out), true),
                   nodes->portViewPos(to, QString::fromLatin1(in), false));
    };
    wire(ring, "layer", sphere, "layers");
    wire(rim, "layer", sphere, "layers");
    wire(sphere, "cubemap", shade, "environment");
    QCOMPARE(session.document().connections().size(), std::size_t{3});
    // Shapes and the sphere's centre (the UV canvas and inspector do this in the Studio).
    session.edit("shapes", [&](Document& d) {
        d.setParam(ring.toStdString(), "shape", test::rectShape(0.40, 0.56, 0.60, 0.64));
        d.setParam(ring.toStdString(), "beta_view", 1.0);
        d.setParam(ring.toStdString(), "alpha_view", 0.0);   // new layers follow the view; this one starts still
        d.setParam(rim.toStdString(), "shape", test::rectShape(0.47, 0.42, 0.53, 0.47));
        d.setParam(sphere.toStdString(), "center", glm::dvec3(0.0));
        d.scene.camera.eye = glm::dvec3(2.0, 0.5, 4.0);
    });
    QVERIFY(nodes->problemText().isEmpty());
    QVERIFY(timeline->setFrameRange(1, 48));

    // gamma: key 1 at frame 1, then 0.3 at frame 48 (typed into the curve editor).
    nodes->selectNodes({shade});
    QCOMPARE(session.currentNode(), shade);
    timeline->jumpToStart();
    QVERIFY(timeline->setKey() > 0);
    timeline->jumpToEnd();
    QVERIFY(timeline->setKey() > 0);
    curves->setSelectedKeys({{shade.toStdString(), "gamma", 1}});
    curves->findChild<QDoubleSpinBox*>(QStringLiteral("curveKeyValue"))->setValue(0.3);
    QCOMPARE(session.document().channelValue(shade.toStdString(), "gamma", 48.0), 0.3);
    // alpha_view of the ring: 0 at frame 1, dragged up to 1 at frame 48 in the curve editor.
    nodes->selectNodes({ring});
    timeline->jumpToStart();
    timeline->setKey();
    timeline->jumpToEnd();
    timeline->setKey();
    // Only alpha_view stays animated on the ring.
    session.edit("keep alpha_view", [&](Document& d) {
        for (const std::string& c : d.channels(ring.toStdString()))
            if (c != "alpha_view") d.removeCurve(ring.toStdString(), c);
    });
    curves->setSelectedKeys({{ring.toStdString(), "alpha_view", 1}});
    curves->frameAll();
    const QPointF key = curves->keyPos({ring.toStdString(), "alpha_view", 1});
    const QPointF target = curves->view()->toScreen(48.0, 1.0);
    test::drag(curves->view(), key.toPoint(), target.toPoint());
    const double alpha48 = session.document().channelValue(ring.toStdString(), "alpha_view", 48.0);
    QVERIFY2(std::abs(alpha48 - 1.0) < 0.05, qPrintable(QString::number(alpha48)));
    QCOMPARE(session.document().curve(ring.toStdString(), "alpha_view")->key(1).time, 48.0);

    // Scrub and play.
    test::drag(timeline->ruler(), QPoint(static_cast<int>(timeline->ruler()->xOfFrame(1.0)), 20),
               QPoint(static_cast<int>(timeline->ruler()->xOfFrame(24.0)), 20));
    QCOMPARE(session.currentFrame(), 24.0);
    timeline->setLoop(false);
    timeline->play();
    timeline->advance(0.5);
    QCOMPARE(session.currentFrame(), 36.0);
    timeline->advance(1.0);
    QVERIFY(!timeline->isPlaying());
    QCOMPARE(session.currentFrame(), 48.0);
    if (!qEnvironmentVariableIsEmpty("GLINT_SHOT_DIR")) {
        timeline->scrubTo(30.0);
        nodes->frameAll();
        curves->frameAll();
        window.grab().save(qEnvironmentVariable("GLINT_SHOT_DIR") + QStringLiteral("/workflow.png"));
    }

    // Save and bake frames 1-48 with the CLI; frame 30 equals the in-process bake.
    const QString dir = QStringLiteral(GLINT_GUI_SCRATCH_DIR) + QStringLiteral("/workflow");
    QDir(dir).removeRecursively();
    QVERIFY(QDir().mkpath(dir));
    const std::string preset = (dir + QStringLiteral("/two_layers.json")).toStdString();
    savePreset(session.document(), preset);
    QProcess cli;
    cli.setProcessChannelMode(QProcess::MergedChannels);
    cli.start(QStringLiteral(GLINT_CLI_PATH),
              {QStringLiteral("bake"), QString::fromStdString(preset), QStringLiteral("--size"), QStringLiteral("16"),
               QStringLiteral("--frames"), QStringLiteral("1-48"), QStringLiteral("--layout"), QStringLiteral("latlong"),
               QStringLiteral("--format"), QStringLiteral("exr"), QStringLiteral("--depth"), QStringLiteral("float"),
               QStringLiteral("--out"), dir + QStringLiteral("/ring.####.exr")});
    QVERIFY(cli.waitForFinished(-1));
    QVERIFY2(cli.exitCode() == 0, cli.readAll().constData());
    QVERIFY(QFileInfo::exists(dir + QStringLiteral("/ring.0001.exr")));
    QVERIFY(QFileInfo::exists(dir + QStringLiteral("/ring.0048.exr")));
    timeline->scrubTo(30.0);
    const Evaluated ev = session.evaluateNow();
    QCOMPARE(ev.sphere.layers.size(), std::size_t{2});
    Baker baker(BakeOptions{1, 0});
    const RgbaImage mine = baker.bakeLatLong(ev.sphere, ev.scene, 64, 32);
    const StoredImage theirs = readStoredImage(dir.toStdString() + "/ring.0030.exr");
    QCOMPARE(theirs.width, 64);
    QVERIFY(theirs.pixels == mine.rgba);
    const StoredImage first = readStoredImage(dir.toStdString() + "/ring.0001.exr");
    QVERIFY(first.pixels != theirs.pixels);   // the animation shows
}

QTEST_MAIN(TestTimeline)
#include "test_timeline.moc"
