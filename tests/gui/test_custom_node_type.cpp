// A node type registered by code, from this file alone (docs/architecture.md, "Adding a
// node type"): "tint", a Layer -> Layer node with one keyable number, appears in the node
// editor's search, goes into a layer's chain, evaluates, is keyed from the inspector,
// saves, loads and bakes — no other source file knows it.
#include <QDoubleSpinBox>
#include <QGraphicsView>
#include <QLineEdit>
#include <QToolButton>
#include <QtTest>

#include "glint/bake/baker.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/preset.hpp"
#include "glint/ui/document/document_session.hpp"
#include "glint/ui/inspector/inspector.hpp"
#include "glint/ui/node_editor/node_editor.hpp"
#include "gui_test_support.hpp"

using namespace glint;

namespace {

// The whole node type: ports, one parameter with its editor metadata, and what it computes.
void registerTint() {
    NodeType t;
    t.name = "tint";
    t.displayName = "Tint";
    t.category = "Operation";
    t.description = "Scales the colour of the layer that comes in.";
    t.inputs = {{"layer", PortType::Layer, false, "the layer to tint"}};
    t.outputs = {{"layer", PortType::Layer, false, "the tinted layer"}};
    t.params = {withUi(numberParam("gain", 1.0, 0.0, 4.0, "multiplies the layer's colour"), "gain", 0.0, 2.0, {}, 0x40c0ff)};
    t.evaluate = [](const NodeEval& n, std::string_view) -> NodeValue {
        const auto in = n.inputs("layer");
        if (in.empty()) n.fail("input 'layer' is not connected");
        LayerSpec l = std::get<LayerSpec>(in.front());
        l.color *= n.number("gain");
        return l;
    };
    builtinNodeTypes().registerType(std::move(t));
}

std::vector<float> bake(const Evaluated& e) {
    Baker baker(BakeOptions{1, 0});
    return baker.bakeCube(e.sphere, e.scene, 24).rgba;
}

}  // namespace

class CustomNodeTypeTest : public QObject {
    Q_OBJECT

    std::unique_ptr<ui::MainWindow> window_;
    ui::DocumentSession* session() { return window_->session(); }

private slots:
    void initTestCase() { registerTint(); }
    void init() {
        window_ = test::makeWindow();
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        QVERIFY(window_->loadSample());
    }
    void cleanup() { window_.reset(); }

    void aTypeFromOneFileIsCreatedEvaluatedKeyedSavedLoadedAndBaked() {
        auto* editor = window_->findChild<ui::NodeEditor*>();
        QVERIFY(editor);
        const Evaluated plain = session()->evaluateNow();

        // In the palette's search, and added with the ring selected: into the ring's chain.
        session()->setCurrentNode(QStringLiteral("ring"));
        QTest::keyClick(editor->view(), Qt::Key_Tab);
        ui::NodeSearchPopup* popup = editor->searchPopup();
        QVERIFY(popup);
        QTest::keyClicks(popup->searchField(), QStringLiteral("tint"));
        QCOMPARE(popup->visibleTypes(), QStringList{"tint"});
        QTest::keyClick(popup->searchField(), Qt::Key_Return);
        QTRY_VERIFY(editor->searchPopup() == nullptr);
        const Document& d = session()->document();
        QVERIFY(d.findNode("tint"));
        QCOMPARE(d.inputsOf("sphere", "layers").front().fromNode, std::string("tint"));
        QCOMPARE(d.inputsOf("tint", "layer").front().fromNode, std::string("ring"));
        QCOMPARE(*layerSourceOf(d, "tint"), std::string("ring"));

        // Evaluated through its own function; at gain 1 it changes nothing.
        QCOMPARE(bake(session()->evaluateNow()), bake(plain));

        // Keyed in the inspector like α: key at frame 1, then a value at frame 10.
        session()->setCurrentNode(QStringLiteral("tint"));
        QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
        auto* key = window_->inspector()->findChild<QToolButton*>(QStringLiteral("key_tint.gain"));
        auto* spin = window_->inspector()->findChild<QDoubleSpinBox*>(QStringLiteral("spin_tint.gain"));
        QVERIFY(key && spin);
        QTest::mouseClick(key, Qt::LeftButton);
        QVERIFY(session()->document().findNode("tint")->animation.contains("gain"));
        session()->setCurrentFrame(10.0);
        QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
        key = window_->inspector()->findChild<QToolButton*>(QStringLiteral("key_tint.gain"));
        spin = window_->inspector()->findChild<QDoubleSpinBox*>(QStringLiteral("spin_tint.gain"));
        spin->setValue(0.5);
        QTest::mouseClick(key, Qt::LeftButton);   // key the changed value
        const Curve& c = session()->document().findNode("tint")->animation.at("gain");
        QCOMPARE(c.keys().size(), std::size_t{2});
        QCOMPARE(c.evaluate(10.0), 0.5);

        // Evaluated at frame 10: the ring's colour at half.
        const Evaluated at10 = session()->evaluateNow();
        QCOMPARE(at10.sphere.layers.front().color, plain.sphere.layers.front().color * 0.5);

        // Saved and loaded: the same document, the same bake.
        const std::filesystem::path file = std::filesystem::path(GLINT_SCRATCH_DIR) / "tinted.json";
        std::filesystem::create_directories(file.parent_path());
        QVERIFY(window_->saveTo(test::qpath(file)));
        const Document back = loadPreset(file);
        QCOMPARE(presetToJson(back), presetToJson(session()->document()));
        EvalContext ctx = session()->evalContext();
        ctx.frame = 10.0;
        const auto baked = bake(evaluate(back, ctx));
        QCOMPARE(baked, bake(at10));
        QVERIFY(baked != bake(plain));
    }
};

GLINT_GUI_TEST_MAIN(CustomNodeTypeTest)
#include "test_custom_node_type.moc"
