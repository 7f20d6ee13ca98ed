// The curve editor (issue 6): dragging a key with the mouse changes its time and value
// (snapped to frames), box selection, tangent handles, interpolation and tangent modes,
// numeric entry, the legend, the current-frame line, and undo back to exact documents.
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QDir>
#include <QListWidget>
#include <QSplitter>
#include <QTest>
#include <QToolButton>

#include "glint/ui/animation/curve_editor.hpp"
#include "glint/ui/document/document_session.hpp"
#include "glint/ui/node_editor/node_editor.hpp"
#include "glint/ui/animation/timeline.hpp"
#include "test_node_editor_support.hpp"

using namespace glint;
using glint::ui::CurveEditor;
using glint::ui::CurveKeyRef;
using glint::ui::DocumentSession;

namespace {

Document animatedDocument() {
    Document d = test::twoLayerDocument();
    d.connect({"rim", "layer", "sphere", "layers"});
    d.setKey("ring", "alpha_view", 1.0, 0.0);
    d.setKey("ring", "alpha_view", 24.0, 1.0);
    d.setKey("ring", "beta_view", 1.0, 0.9);
    d.setKey("ring", "beta_view", 12.0, 0.5);
    d.setKey("ring", "beta_view", 24.0, 0.9);
    d.setKey("shade", "gamma", 1.0, 1.0);
    d.setKey("shade", "gamma", 48.0, 0.5);
    d.setKey(kSceneOwner, "camera.eye.x", 1.0, -3.0);
    d.setKey(kSceneOwner, "camera.eye.x", 48.0, 3.0);
    d.setFrameRange(FrameRange{1, 48});
    return d;
}

struct Fixture {
    DocumentSession session;
    CurveEditor editor{session};

    explicit Fixture(Document doc, const char* node = "ring") {
        session.reset(std::move(doc), {});
        session.setCurrentNode(QString::fromLatin1(node));
        editor.resize(1000, 500);
        editor.show();
        QVERIFY(QTest::qWaitForWindowExposed(&editor));
        editor.frameAll();
    }
    QWidget* view() const { return editor.view(); }
    QPoint at(const CurveKeyRef& k) const { return editor.keyPos(k).toPoint(); }
    QPoint screen(double t, double v) const { return editor.view()->toScreen(t, v).toPoint(); }
};

const CurveKeyRef alphaLast{"ring", "alpha_view", 1};
const CurveKeyRef alphaFirst{"ring", "alpha_view", 0};

}  // namespace

class TestCurveEditor : public QObject {
    Q_OBJECT
private slots:
    void listsTheCurrentNodesAndTheScenesCurves();
    void draggingAKeyChangesItsTimeAndValue();
    void boxSelectsAndSetsInterpolationAndTangentMode();
    void dragsTangentHandles();
    void numericEntryAndDelete();
    void currentFrameLineFollowsTheSession();
    void undoRestoresExactStates();
    void screenshotForTheDocs();
};

void TestCurveEditor::listsTheCurrentNodesAndTheScenesCurves() {
    Fixture f{animatedDocument()};
    const auto& ch = f.editor.channels();
    QCOMPARE(ch.size(), std::size_t{3});
    QCOMPARE(ch[0].channel, std::string("alpha_view"));
    QCOMPARE(ch[1].channel, std::string("beta_view"));
    QCOMPARE(ch[2].owner, std::string());
    QCOMPARE(ch[2].channel, std::string("camera.eye.x"));
    QVERIFY(f.editor.isVisible(ch[0]));
    QVERIFY(!f.editor.isVisible(ch[2]));   // scene curves start hidden next to a node's
    QCOMPARE(f.editor.legend()->count(), 3);
    const NodeType* highlight = builtinNodeTypes().find(node_types::kHighlight);
    QVERIFY(ui::curveColor("alpha_view", highlight) != ui::curveColor("beta_view", highlight));
    QCOMPARE(ui::curveColor("alpha_view", highlight), QColor(0xff, 0x5c, 0x5c));   // the type's colour

    // Hiding a curve in the legend: its keys can't be picked any more.
    f.editor.legend()->item(0)->setCheckState(Qt::Unchecked);
    QVERIFY(!f.editor.isVisible(ch[0]));
    test::click(f.view(), f.at(alphaLast));
    QVERIFY(f.editor.selectedKeys().empty());
    f.editor.legend()->item(0)->setCheckState(Qt::Checked);
    test::click(f.view(), f.at(alphaLast));
    QCOMPARE(f.editor.selectedKeys(), std::set<CurveKeyRef>{alphaLast});

    // Another node: its curves.
    f.session.setCurrentNode(QStringLiteral("shade"));
    QCOMPARE(f.editor.channels().front().channel, std::string("gamma"));
    QVERIFY(f.editor.selectedKeys().empty());
    // No node: the scene's, shown.
    f.session.setCurrentNode({});
    QCOMPARE(f.editor.channels().size(), std::size_t{1});
    QVERIFY(f.editor.isVisible(f.editor.channels().front()));
}

void TestCurveEditor::draggingAKeyChangesItsTimeAndValue() {
    Fixture f{animatedDocument()};
    const Document before = f.session.document();
    const int count = f.session.undoStack()->count();

    const QPoint to = f.screen(30.3, 0.6);
    test::drag(f.view(), f.at(alphaLast), to);
    const Curve* alpha = f.session.document().curve("ring", "alpha_view");
    QCOMPARE(alpha->size(), std::size_t{2});
    QCOMPARE(alpha->key(1).time, 30.0);   // snapped to a whole frame
    const double expected = f.editor.view()->toData(QPointF(to)).y() -
                            f.editor.view()->toData(QPointF(f.screen(24.0, 1.0))).y() + 1.0;
    QVERIFY2(std::abs(alpha->key(1).value - expected) < 1e-9, qPrintable(QString::number(alpha->key(1).value)));
    QVERIFY(std::abs(alpha->key(1).value - 0.6) < 0.02);
    QCOMPARE(f.session.undoStack()->count(), count + 1);   // the whole drag is one step
    QCOMPARE(f.editor.selectedKeys(), std::set<CurveKeyRef>{alphaLast});

    // Past its neighbour: the keys reorder and the selection follows the dragged key.
    test::drag(f.view(), f.at(alphaFirst), f.screen(40.0, 0.0));
    alpha = f.session.document().curve("ring", "alpha_view");
    QCOMPARE(alpha->key(0).time, 30.0);
    QCOMPARE(alpha->key(1).time, 40.0);
    QCOMPARE(f.editor.selectedKeys(), (std::set<CurveKeyRef>{{"ring", "alpha_view", 1}}));

    // Without snapping the time follows the mouse.
    f.editor.setSnapToFrames(false);
    test::drag(f.view(), f.at({"ring", "alpha_view", 0}), f.screen(20.5, 0.6));
    QVERIFY(std::abs(f.session.document().curve("ring", "alpha_view")->key(0).time - 20.5) < 0.1);

    f.session.undoStack()->undo();
    f.session.undoStack()->undo();
    f.session.undoStack()->undo();
    QVERIFY(f.session.document() == before);
}

void TestCurveEditor::boxSelectsAndSetsInterpolationAndTangentMode() {
    Fixture f{animatedDocument()};
    // A box around frames 6..30 over every value: beta's key at 12 and both keys at 24.
    test::drag(f.view(), f.screen(6.0, 1.05), f.screen(30.0, -0.05));
    const std::set<CurveKeyRef> expected{{"ring", "alpha_view", 1}, {"ring", "beta_view", 1}, {"ring", "beta_view", 2}};
    QCOMPARE(f.editor.selectedKeys(), expected);
    QVERIFY(f.session.document() == animatedDocument());   // selecting is no edit

    f.editor.findChild<QToolButton*>(QStringLiteral("curveLinear"))->click();
    const Document& d = f.session.document();
    QCOMPARE(d.curve("ring", "beta_view")->key(1).interpolation, Interpolation::Linear);
    QCOMPARE(d.curve("ring", "alpha_view")->key(1).interpolation, Interpolation::Linear);
    QCOMPARE(d.curve("ring", "beta_view")->key(0).interpolation, Interpolation::Bezier);
    f.editor.findChild<QToolButton*>(QStringLiteral("curveConstant"))->click();
    QCOMPARE(f.session.document().curve("ring", "beta_view")->key(1).interpolation, Interpolation::Constant);
    // Constant holds until the next key.
    QCOMPARE(f.session.document().channelValue("ring", "beta_view", 20.0), 0.5);
    f.editor.findChild<QToolButton*>(QStringLiteral("curveBroken"))->click();
    QCOMPARE(f.session.document().curve("ring", "beta_view")->key(1).tangentMode, TangentMode::Broken);
    f.editor.findChild<QToolButton*>(QStringLiteral("curveAuto"))->click();
    QCOMPARE(f.session.document().curve("ring", "beta_view")->key(1).tangentMode, TangentMode::Auto);

    // Shift adds to the selection.
    test::drag(f.view(), f.screen(0.0, 1.05), f.screen(2.0, 0.8), Qt::ShiftModifier);
    QCOMPARE(f.editor.selectedKeys().size(), std::size_t{4});
}

void TestCurveEditor::dragsTangentHandles() {
    Fixture f{animatedDocument()};
    const CurveKeyRef mid{"ring", "beta_view", 1};   // the dip at frame 12: flat auto tangent
    test::click(f.view(), f.at(mid));
    QCOMPARE(f.editor.selectedKeys(), std::set<CurveKeyRef>{mid});
    const Key before = f.session.document().curve("ring", "beta_view")->key(1);
    QCOMPARE(before.tangentMode, TangentMode::Auto);
    QCOMPARE(before.right.dv, 0.0);

    const QPoint handle = f.editor.handlePos(mid, true).toPoint();
    const int count = f.session.undoStack()->count();
    test::drag(f.view(), handle, handle + QPoint(0, -40));
    const Key after = f.session.document().curve("ring", "beta_view")->key(1);
    QCOMPARE(after.tangentMode, TangentMode::Free);   // dragging an auto handle frees it
    QVERIFY(after.right.dv > 0.0);
    QVERIFY(after.left.dv < 0.0);   // free: the other side turns with it
    QCOMPARE(f.session.undoStack()->count(), count + 1);
    // The curve now rises through the key.
    QVERIFY(f.session.document().channelValue("ring", "beta_view", 13.0) > 0.5);

    // Broken: the left handle stays where it is.
    f.editor.setTangentMode(TangentMode::Broken);
    const Key broken = f.session.document().curve("ring", "beta_view")->key(1);
    const QPoint left = f.editor.handlePos(mid, false).toPoint();
    test::drag(f.view(), left, left + QPoint(0, 50));
    const Key afterLeft = f.session.document().curve("ring", "beta_view")->key(1);
    QVERIFY(afterLeft.left.dv < broken.left.dv);
    QCOMPARE(afterLeft.right, broken.right);
}

void TestCurveEditor::numericEntryAndDelete() {
    Fixture f{animatedDocument()};
    f.editor.setSelectedKeys({alphaLast});
    auto* time = f.editor.findChild<QDoubleSpinBox*>(QStringLiteral("curveKeyTime"));
    auto* value = f.editor.findChild<QDoubleSpinBox*>(QStringLiteral("curveKeyValue"));
    QVERIFY(time && value);
    QVERIFY(time->isEnabled());
    QCOMPARE(time->value(), 24.0);
    time->setValue(18.0);
    value->setValue(0.75);
    const Curve* alpha = f.session.document().curve("ring", "alpha_view");
    QCOMPARE(alpha->key(1).time, 18.0);
    QCOMPARE(alpha->key(1).value, 0.75);
    // A time that is taken is refused.
    QVERIFY(!f.editor.setSelectedTime(1.0));
    QCOMPARE(f.session.document().curve("ring", "alpha_view")->key(1).time, 18.0);
    QCOMPARE(time->value(), 18.0);

    // Delete the key, then the last one: the channel is no longer animated.
    f.view()->setFocus();
    QTest::keyClick(f.view(), Qt::Key_Delete);
    QCOMPARE(f.session.document().curve("ring", "alpha_view")->size(), std::size_t{1});
    f.editor.setSelectedKeys({alphaFirst});
    QVERIFY(f.editor.deleteSelectedKeys());
    QVERIFY(f.session.document().curve("ring", "alpha_view") == nullptr);
    QCOMPARE(f.editor.channels().front().channel, std::string("beta_view"));
}

void TestCurveEditor::currentFrameLineFollowsTheSession() {
    Fixture f{animatedDocument()};
    f.session.setCurrentFrame(7.0);
    QCOMPARE(f.editor.view()->currentFrameX(), f.editor.view()->toScreen(7.0, 0.0).x());
    // Clicking in the ruler strip moves the frame (the timeline follows the session).
    ui::Timeline timeline(f.session);
    const QPoint ruler(static_cast<int>(f.editor.view()->toScreen(15.2, 0.0).x()), 8);
    test::click(f.view(), ruler);
    QCOMPARE(f.session.currentFrame(), 15.0);
    QCOMPARE(timeline.findChild<QDoubleSpinBox*>(QStringLiteral("timelineFrame"))->value(), 15.0);
    QCOMPARE(f.session.undoStack()->count(), 0);
}

void TestCurveEditor::undoRestoresExactStates() {
    Fixture f{animatedDocument()};
    std::vector<Document> states{f.session.document()};
    test::drag(f.view(), f.at(alphaLast), f.screen(20.0, 0.5));
    states.push_back(f.session.document());
    f.editor.setInterpolation(Interpolation::Constant);
    states.push_back(f.session.document());
    test::click(f.view(), f.at({"ring", "beta_view", 1}));
    const QPoint h = f.editor.handlePos({"ring", "beta_view", 1}, true).toPoint();
    test::drag(f.view(), h, h + QPoint(10, -30));
    states.push_back(f.session.document());
    f.editor.setSelectedValue(0.25);
    states.push_back(f.session.document());
    f.editor.deleteSelectedKeys();
    states.push_back(f.session.document());
    for (std::size_t i = 1; i < states.size(); ++i) QVERIFY(!(states[i] == states[i - 1]));

    for (auto i = states.size() - 1; i > 0; --i) {
        QVERIFY(f.session.document() == states[i]);
        f.session.undoStack()->undo();
    }
    QVERIFY(f.session.document() == states[0]);
    for (std::size_t i = 1; i < states.size(); ++i) {
        f.session.undoStack()->redo();
        QVERIFY(f.session.document() == states[i]);
    }
}

// With GLINT_SHOT_DIR set: the node editor, timeline and curve editor together, saved as
// PNG (the picture in docs/node-editor.md).
void TestCurveEditor::screenshotForTheDocs() {
    const QString dir = qEnvironmentVariable("GLINT_SHOT_DIR");
    if (dir.isEmpty()) QSKIP("set GLINT_SHOT_DIR to write the screenshot");
    DocumentSession session;
    session.reset(animatedDocument(), {});
    QWidget window;
    window.resize(1280, 760);
    auto* split = new QSplitter(Qt::Vertical, &window);
    auto* nodes = new ui::NodeEditor(session);
    auto* timeline = new ui::Timeline(session);
    auto* curves = new CurveEditor(session);
    split->addWidget(nodes);
    split->addWidget(timeline);
    split->addWidget(curves);
    split->setSizes({330, 80, 350});
    split->resize(window.size());
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    nodes->selectNodes({QStringLiteral("ring")});
    session.setCurrentFrame(12.0);
    nodes->frameAll();
    curves->frameAll();
    curves->setSelectedKeys({{"ring", "beta_view", 1}});
    QTest::qWait(50);
    QVERIFY(window.grab().save(dir + QStringLiteral("/node_editor_curves.png")));
}

QTEST_MAIN(TestCurveEditor)
#include "test_curve_editor.moc"
