// The node editor (issue 6): adding nodes from the search popup, typed and acyclic wires
// drawn with the mouse, connecting layers changes the bake, reconnecting and
// disconnecting by a wire's end, moves, delete, rename, copy/paste between documents,
// problem markers, and undo back to the exact documents.
#include <QClipboard>
#include <QContextMenuEvent>
#include <QGraphicsItem>
#include <QGraphicsScene>
#include <QGraphicsView>
#include <QLineEdit>
#include <QMimeData>
#include <QTest>

#include "glint/graph/evaluate.hpp"
#include "glint/graph/preset.hpp"
#include "glint/ui/document/document_helpers.hpp"
#include "glint/ui/document/document_session.hpp"
#include "glint/ui/node_editor/node_editor.hpp"
#include "test_node_editor_support.hpp"

using namespace glint;
using glint::ui::DocumentSession;
using glint::ui::NodeEditor;

namespace {

NodeTypeRegistry& passRegistry() {
    static NodeTypeRegistry r = [] {
        NodeTypeRegistry reg = makeBuiltinRegistry();
        NodeType pass;
        pass.name = "pass";
        pass.displayName = "Pass";
        pass.category = "Utility";
        pass.inputs = {{"in", PortType::Layer, true, ""}};
        pass.outputs = {{"out", PortType::Layer, false, ""}};
        pass.evaluate = [](const NodeEval& n, std::string_view) -> NodeValue { return n.inputs("in").front(); };
        reg.registerType(pass);
        return reg;
    }();
    return r;
}

struct Fixture {
    DocumentSession session;
    NodeEditor editor{session};

    explicit Fixture(Document doc) {
        session.reset(std::move(doc), {});
        editor.resize(1000, 640);
        editor.show();
        QVERIFY(QTest::qWaitForWindowExposed(&editor));
        editor.frameAll();
    }
    QWidget* viewport() const { return editor.view()->viewport(); }
    QPoint port(const char* node, const char* name, bool output) const {
        return editor.portViewPos(QString::fromLatin1(node), QString::fromLatin1(name), output);
    }
    QPoint title(const char* node) const {
        const QPointF p = editor.nodeScenePos(QString::fromLatin1(node)) + QPointF(40.0, 12.0);
        return editor.view()->mapFromScene(p);
    }
};

}  // namespace

class TestNodeEditor : public QObject {
    Q_OBJECT
private slots:
    void addsNodesFromTheSearchPopup();
    void addsNodesFromTheRightClickPopup();
    void refusesWiresBetweenIncompatiblePorts();
    void refusesCycles();
    void connectingASecondLayerChangesTheBake();
    void reconnectsAndDisconnectsByDraggingAWireEnd();
    void movesSelectsDeletesAndUndoesToExactStates();
    void renamesKeepingWires();
    void copiesAndPastesBetweenDocuments();
    void duplicates();
    void marksNodesThatCannotEvaluate();
    void rebuildsOnlyWhenNodesOrWiresChange();
};

void TestNodeEditor::addsNodesFromTheSearchPopup() {
    Fixture f{Document{}};
    const Document empty = f.session.document();
    QTest::keyClick(f.editor.view(), Qt::Key_Tab);
    ui::NodeSearchPopup* popup = f.editor.searchPopup();
    QVERIFY(popup != nullptr);
    QVERIFY(popup->isVisible());
    QCOMPARE(popup->visibleTypes(), (QStringList{"highlight", "guide_sphere", "toon_shading", "translate", "rotate",
                                                 "scale", "split", "square", "bend"}));

    QTest::keyClicks(popup->searchField(), QStringLiteral("sphere"));
    QCOMPARE(popup->visibleTypes(), QStringList{"guide_sphere"});
    QTest::keyClick(popup->searchField(), Qt::Key_Return);
    QTRY_VERIFY(f.editor.searchPopup() == nullptr);

    const Document& d = f.session.document();
    QCOMPARE(d.nodes().size(), std::size_t{1});
    QCOMPARE(d.nodes()[0].type, std::string("guide_sphere"));
    QVERIFY(d.nodes()[0].position.has_value());   // placed where the popup was opened
    QCOMPARE(f.session.currentNode(), QStringLiteral("guide_sphere"));

    // The category name finds its types too; Down moves the choice.
    QTest::keyClick(f.editor.view(), Qt::Key_Tab);
    popup = f.editor.searchPopup();
    QVERIFY(popup != nullptr);
    QTest::keyClicks(popup->searchField(), QStringLiteral("high"));
    QCOMPARE(popup->currentType(), QStringLiteral("highlight"));
    QTest::keyClick(popup->searchField(), Qt::Key_Return);
    QTRY_VERIFY(f.editor.searchPopup() == nullptr);
    QCOMPARE(f.session.document().nodes().size(), std::size_t{2});
    QCOMPARE(f.session.document().nodes()[1].type, std::string("highlight"));

    f.session.undoStack()->undo();
    f.session.undoStack()->undo();
    QVERIFY(f.session.document() == empty);
}

void TestNodeEditor::addsNodesFromTheRightClickPopup() {
    Fixture f{Document{}};
    const QPoint at(300, 200);
    const QPointF scene = f.editor.view()->mapToScene(at);
    QContextMenuEvent menu(QContextMenuEvent::Mouse, at, f.viewport()->mapToGlobal(at));
    QApplication::sendEvent(f.viewport(), &menu);
    ui::NodeSearchPopup* popup = f.editor.searchPopup();
    QVERIFY(popup != nullptr);
    QTest::keyClicks(popup->searchField(), QStringLiteral("toon"));
    QCOMPARE(popup->visibleTypes(), QStringList{"toon_shading"});
    QTest::keyClick(popup->searchField(), Qt::Key_Return);
    QCOMPARE(f.session.document().nodes().size(), std::size_t{1});
    // Placed under the click, and the view didn't move.
    QCOMPARE(f.editor.view()->mapToScene(at), scene);
    const glm::dvec2 pos = *f.session.document().nodes()[0].position;
    QVERIFY(std::abs(pos.x + 90.0 - scene.x()) <= 20.0);
    QVERIFY(std::abs(pos.y + 13.0 - scene.y()) <= 20.0);
}

void TestNodeEditor::refusesWiresBetweenIncompatiblePorts() {
    Document doc;
    doc.addNode("spot", "highlight", glm::dvec2(0.0, 0.0));
    doc.addNode("shade", "toon_shading", glm::dvec2(300.0, 0.0));
    Fixture f{doc};
    const Document before = f.session.document();
    const int undoCount = f.session.undoStack()->count();

    // A layer output onto a cube-map input.
    test::drag(f.viewport(), f.port("spot", "layer", true), f.port("shade", "environment", false));
    QVERIFY(f.session.document() == before);
    QCOMPARE(f.session.undoStack()->count(), undoCount);
    QVERIFY2(f.editor.statusMessage().contains(QStringLiteral("Can't connect")), qPrintable(f.editor.statusMessage()));

    // The same through the API.
    QVERIFY(!f.editor.connectPorts({"spot", "layer", "shade", "environment"}));
    QVERIFY(f.session.document() == before);
}

void TestNodeEditor::refusesCycles() {
    Document doc(passRegistry());
    doc.addNode("p1", "pass", glm::dvec2(0.0, 0.0));
    doc.addNode("p2", "pass", glm::dvec2(300.0, 0.0));
    doc.connect({"p1", "out", "p2", "in"});
    Fixture f{doc};
    const Document before = f.session.document();

    test::drag(f.viewport(), f.port("p2", "out", true), f.port("p1", "in", false));
    QVERIFY(f.session.document() == before);
    QVERIFY2(f.editor.statusMessage().contains(QStringLiteral("cycle")), qPrintable(f.editor.statusMessage()));
    // A node onto itself, too.
    test::drag(f.viewport(), f.port("p1", "out", true), f.port("p1", "in", false));
    QVERIFY(f.session.document() == before);
}

void TestNodeEditor::connectingASecondLayerChangesTheBake() {
    Fixture f{test::twoLayerDocument()};
    const Document before = f.session.document();
    const std::vector<float> oneLayer = test::bakeNow(f.session);

    test::drag(f.viewport(), f.port("rim", "layer", true), f.port("sphere", "layers", false));
    const auto layers = f.session.document().inputsOf("sphere", "layers");
    QCOMPARE(layers.size(), std::size_t{2});
    QCOMPARE(layers[1].fromNode, std::string("rim"));
    QCOMPARE(f.session.evaluateNow().sphere.layers.size(), std::size_t{2});
    const std::vector<float> twoLayers = test::bakeNow(f.session);
    QVERIFY(twoLayers != oneLayer);

    f.session.undoStack()->undo();
    QVERIFY(f.session.document() == before);
    QVERIFY(test::bakeNow(f.session) == oneLayer);
    f.session.undoStack()->redo();
    QVERIFY(test::bakeNow(f.session) == twoLayers);
}

void TestNodeEditor::reconnectsAndDisconnectsByDraggingAWireEnd() {
    Fixture f{test::twoLayerDocument()};
    const Document before = f.session.document();

    // Pick the ring -> sphere wire up at the sphere's input and drop it on the canvas.
    const QPoint input = f.port("sphere", "layers", false);
    test::drag(f.viewport(), input, input + QPoint(-60, 140));
    QVERIFY(f.session.document().inputsOf("sphere", "layers").empty());
    f.session.undoStack()->undo();
    QVERIFY(f.session.document() == before);

    // Pick its output end up (just beside the ring's port, on the wire) and move it to rim.
    const QPoint out = f.port("ring", "layer", true) + QPoint(24, 0);
    test::drag(f.viewport(), out, f.port("rim", "layer", true));
    if (!qEnvironmentVariableIsEmpty("GLINT_SHOT_DIR"))
        f.editor.grab().save(qEnvironmentVariable("GLINT_SHOT_DIR") + QStringLiteral("/node_editor_reconnect.png"));
    QVERIFY2(f.session.document().inputsOf("sphere", "layers").size() == 1, qPrintable(f.editor.statusMessage()));
    const auto layers = f.session.document().inputsOf("sphere", "layers");
    QCOMPARE(layers.size(), std::size_t{1});
    QCOMPARE(layers[0].fromNode, std::string("rim"));
    QCOMPARE(f.session.undoStack()->undoText(), QStringLiteral("Reconnect"));
    f.session.undoStack()->undo();
    QVERIFY(f.session.document() == before);
}

void TestNodeEditor::movesSelectsDeletesAndUndoesToExactStates() {
    Fixture f{test::twoLayerDocument()};
    std::vector<Document> states{f.session.document()};

    // Clicking a node makes it the current node.
    test::click(f.viewport(), f.title("rim"));
    QCOMPARE(f.session.currentNode(), QStringLiteral("rim"));
    QCOMPARE(f.editor.selectedNodes(), QStringList{"rim"});

    // Drag it: one undo step, position snapped to the grid and saved.
    const int count = f.session.undoStack()->count();
    const double z = f.editor.view()->transform().m11();
    test::drag(f.viewport(), f.title("rim"), f.title("rim") + QPoint(static_cast<int>(103 * z), static_cast<int>(61 * z)));
    QCOMPARE(f.session.undoStack()->count(), count + 1);
    const glm::dvec2 moved = *f.session.document().findNode("rim")->position;
    QCOMPARE(moved, glm::dvec2(100.0, 220.0));
    states.push_back(f.session.document());
    const Document reloaded = presetFromJson(presetToJson(f.session.document()));
    QCOMPARE(*reloaded.findNode("rim")->position, moved);   // positions are saved in the preset

    // Connect, then delete the sphere with the Delete key (its wires go with it).
    QVERIFY(f.editor.connectPorts({"rim", "layer", "sphere", "layers"}));
    states.push_back(f.session.document());
    f.editor.selectNodes({"sphere"});
    QCOMPARE(f.session.currentNode(), QStringLiteral("sphere"));
    f.editor.view()->setFocus();
    QTest::keyClick(f.editor.view(), Qt::Key_Delete);
    QVERIFY(f.session.document().findNode("sphere") == nullptr);
    QVERIFY(f.session.document().connections().empty());
    // The deleted node's panels move on to the first layer (every panel shows the same node).
    QCOMPARE(f.session.currentNode(), QString::fromStdString(ui::highlightLayers(f.session.document()).front()));
    states.push_back(f.session.document());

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

void TestNodeEditor::renamesKeepingWires() {
    Fixture f{test::twoLayerDocument()};
    const Document before = f.session.document();
    f.editor.selectNodes({"ring"});
    QVERIFY(f.editor.renameNode("ring", "angel_ring"));
    QCOMPARE(f.session.currentNode(), QStringLiteral("angel_ring"));
    QCOMPARE(f.session.document().inputsOf("sphere", "layers").front().fromNode, std::string("angel_ring"));
    QVERIFY(!f.editor.renameNode("angel_ring", "sphere"));
    QVERIFY(!f.editor.renameNode("angel_ring", "two words"));
    QVERIFY(f.editor.statusMessage().contains(QStringLiteral("rename")));
    f.session.undoStack()->undo();
    QVERIFY(f.session.document() == before);
}

void TestNodeEditor::copiesAndPastesBetweenDocuments() {
    Fixture a{test::twoLayerDocument()};
    a.session.edit("key", [](Document& d) { d.setKey("ring", "alpha_view", 1.0, 0.5); });
    a.editor.selectNodes({"ring", "sphere"});
    a.editor.copySelection();
    QVERIFY(QApplication::clipboard()->mimeData()->hasFormat(QString::fromLatin1(NodeEditor::kClipboardMime)));

    Fixture b{Document{}};
    const QStringList pasted = b.editor.paste();
    QCOMPARE(pasted, (QStringList{"ring", "sphere"}));
    const Document& d = b.session.document();
    QCOMPARE(d.nodes().size(), std::size_t{2});
    QCOMPARE(d.findNode("ring")->params, a.session.document().findNode("ring")->params);
    QCOMPARE(d.findNode("ring")->animation, a.session.document().findNode("ring")->animation);
    QCOMPARE(d.inputsOf("sphere", "layers").size(), std::size_t{1});
    QCOMPARE(b.editor.selectedNodes(), (QStringList{"ring", "sphere"}));
    QCOMPARE(b.session.undoStack()->count(), 1);

    // Pasting again into the first document gives fresh ids.
    const QStringList again = a.editor.paste();
    QCOMPARE(again, (QStringList{"ring_2", "sphere_2"}));
    QCOMPARE(a.session.document().inputsOf("sphere_2", "layers").front().fromNode, std::string("ring_2"));

    // Text that isn't a preset is refused with a message.
    QApplication::clipboard()->setText(QStringLiteral("hello"));
    QVERIFY(b.editor.paste().isEmpty());
    QVERIFY(b.editor.statusMessage().contains(QStringLiteral("no Glint nodes")));
}

void TestNodeEditor::duplicates() {
    Fixture f{test::twoLayerDocument()};
    f.editor.selectNodes({"rim"});
    f.editor.view()->setFocus();
    QTest::keyClick(f.editor.view(), Qt::Key_D, Qt::ControlModifier);
    QVERIFY(f.session.document().findNode("rim_2") != nullptr);
    QCOMPARE(*f.session.document().findNode("rim_2")->position, glm::dvec2(40.0, 200.0));
    QCOMPARE(f.editor.selectedNodes(), QStringList{"rim_2"});
}

void TestNodeEditor::marksNodesThatCannotEvaluate() {
    Document doc = test::twoLayerDocument();
    doc.resetParam("sphere", "center");   // no centre and no mesh: can't evaluate
    Fixture f{doc};
    QVERIFY2(!f.editor.nodeProblem("sphere").isEmpty(), "the sphere is marked");
    QVERIFY(f.editor.nodeProblem("ring").isEmpty());
    QVERIFY(f.editor.problemText().contains(QStringLiteral("sphere")));
    f.session.edit("centre", [](Document& d) { d.setParam("sphere", "center", glm::dvec3(0.0)); });
    QVERIFY(f.editor.nodeProblem("sphere").isEmpty());
    QVERIFY(f.editor.problemText().isEmpty());

    // Problems of a preset that failed to load are listed with their place.
    f.editor.showLoadProblems({Diagnostic{"shot.json", "nodes[1].params.gamma", "must be in [0, 1], got 2"}});
    QVERIFY(f.editor.problemText().contains(QStringLiteral("shot.json: nodes[1].params.gamma")));
}

// Issue 14: a parameter edit, a key or a node moved elsewhere leaves the items and wires
// in place (no rebuild: the latency of a drag in another panel); adding, removing or
// wiring nodes, and undoing it, rebuilds them.
void TestNodeEditor::rebuildsOnlyWhenNodesOrWiresChange() {
    Fixture f{test::twoLayerDocument()};
    const auto wires = [&] {
        int n = 0;
        for (QGraphicsItem* item : f.editor.scene()->items())
            if (item->type() == QGraphicsItem::UserType + 602) ++n;   // node_editor::WireItem::Type
        return n;
    };
    const int rebuilds = f.editor.fullRebuilds();
    const int wireItems = wires();
    const std::string layer = ui::highlightLayers(f.session.document()).front();
    f.session.edit(QStringLiteral("alpha"), [&](Document& d) { d.setParam(layer, "alpha_view", 0.25); });
    f.session.edit(QStringLiteral("key"), [&](Document& d) { d.setKey(layer, "beta_view", 3.0, 0.5); });
    const QPointF before = f.editor.nodeScenePos(QStringLiteral("sphere"));
    f.session.edit(QStringLiteral("move"), [&](Document& d) { d.setPosition("sphere", glm::dvec2(before.x() + 80.0, before.y() + 40.0)); });
    QCOMPARE(f.editor.fullRebuilds(), rebuilds);
    QCOMPARE(f.editor.nodeScenePos(QStringLiteral("sphere")), before + QPointF(80.0, 40.0));   // moved all the same
    QCOMPARE(wires(), wireItems);
    f.session.undoStack()->undo();   // the move back: still no rebuild
    QCOMPARE(f.editor.nodeScenePos(QStringLiteral("sphere")), before);
    QCOMPARE(f.editor.fullRebuilds(), rebuilds);

    // Structure: a new node (a highlight comes wired to the sphere, issue 28), a wire
    // removed, undo of both.
    const QString added = f.editor.addNode(QStringLiteral("highlight"), QPointF(0.0, 300.0));
    QVERIFY(!added.isEmpty());
    QCOMPARE(f.editor.fullRebuilds(), rebuilds + 1);
    QCOMPARE(wires(), wireItems + 1);
    QVERIFY(f.editor.disconnectPorts({added.toStdString(), "layer", "sphere", "layers"}));
    QCOMPARE(f.editor.fullRebuilds(), rebuilds + 2);
    QCOMPARE(wires(), wireItems);
    f.session.undoStack()->undo();
    f.session.undoStack()->undo();
    QCOMPARE(f.editor.fullRebuilds(), rebuilds + 4);
    QCOMPARE(wires(), wireItems);
    QVERIFY(f.editor.nodeScenePos(added).isNull());
}

QTEST_MAIN(TestNodeEditor)
#include "test_node_editor.moc"
