// Inspector: parameters set from spin boxes and sliders (a drag is one undo step), the
// inspector follows the session's current node, and the key buttons create curve keys
// with their four states.
#include <QDoubleSpinBox>
#include <QCheckBox>
#include <QSlider>
#include <QToolButton>
#include <QtTest>

#include "glint/graph/document.hpp"
#include "glint/ui/document/document_session.hpp"
#include "glint/ui/inspector/inspector.hpp"
#include "gui_test_support.hpp"

using glint::Document;

class InspectorTest : public QObject {
    Q_OBJECT

    std::unique_ptr<glint::ui::MainWindow> window_;
    glint::ui::DocumentSession* session() { return window_->session(); }
    glint::ui::Inspector* inspector() { return window_->inspector(); }
    template <class W>
    W* widget(const QString& name) {
        QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
        W* w = inspector()->findChild<W*>(name);
        if (!w) qWarning() << "no widget" << name;
        return w;
    }
    QString keyState(const QString& name) { return widget<QToolButton>(name)->property("keyState").toString(); }
    double param(const std::string& node, const std::string& name) {
        return std::get<double>(*session()->document().param(node, name));
    }

private slots:
    void init() {
        window_ = glint::test::makeWindow();
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        QVERIFY(window_->loadSample());
        session()->setCurrentNode(QStringLiteral("ring"));
    }
    void cleanup() { window_.reset(); }

    void spinBoxEditsAndUndoRestores() {
        const Document before = session()->document();
        auto* spin = widget<QDoubleSpinBox>(QStringLiteral("spin_ring.alpha_view"));
        QVERIFY(spin);
        QCOMPARE(spin->value(), 1.0);
        spin->setValue(0.25);
        QCOMPARE(param("ring", "alpha_view"), 0.25);
        const Document after = session()->document();
        session()->undoStack()->undo();
        QVERIFY(session()->document() == before);
        QCOMPARE(spin->value(), 1.0);   // the widget follows the document
        session()->undoStack()->redo();
        QVERIFY(session()->document() == after);

        // A refused value leaves the document as it was (dv_min above dv_max).
        auto* dvMin = widget<QDoubleSpinBox>(QStringLiteral("spin_ring.dv_min"));
        const Document now = session()->document();
        dvMin->setValue(0.9);
        QVERIFY(session()->document() == now);
        QCOMPARE(dvMin->value(), -0.25);
    }

    void sliderDragIsOneUndoStep() {
        auto* slider = widget<QSlider>(QStringLiteral("slider_ring.beta_view"));
        QVERIFY(slider);
        const Document before = session()->document();
        const int index = session()->undoStack()->index();
        slider->setSliderDown(true);   // sliderPressed
        for (int v : {600, 650, 700, 750}) slider->setValue(v);
        slider->setSliderDown(false);
        QCOMPARE(session()->undoStack()->index(), index + 1);
        QVERIFY(std::abs(param("ring", "beta_view") - (-1.0 + 3.0 * 0.75)) < 1e-12);   // slider spans [-1, 2]
        session()->undoStack()->undo();
        QVERIFY(session()->document() == before);
    }

    void followsTheCurrentNode() {
        session()->setCurrentNode(QStringLiteral("shade"));
        QCOMPARE(inspector()->targetNode(), QStringLiteral("shade"));
        QCOMPARE(inspector()->shownNodes().front(), std::string("shade"));
        auto* gamma = widget<QDoubleSpinBox>(QStringLiteral("spin_shade.gamma"));
        QVERIFY(gamma);
        gamma->setValue(0.5);
        QCOMPARE(param("shade", "gamma"), 0.5);
        // The guide sphere's centre: "auto" (from the mesh) until it is set.
        auto* autoCentre = widget<QCheckBox>(QStringLiteral("auto_sphere.center"));
        QVERIFY(autoCentre && autoCentre->isChecked());
        autoCentre->setChecked(false);
        const auto centre = session()->document().param("sphere", "center");
        QVERIFY(centre.has_value());
        QCOMPARE(std::get<glm::dvec3>(*centre), *session()->evalContext().defaultOrigin);
        auto* y = widget<QDoubleSpinBox>(QStringLiteral("spin_sphere.center.y"));
        QVERIFY(y->isEnabled());
        y->setValue(1.25);
        QCOMPARE(std::get<glm::dvec3>(*session()->document().param("sphere", "center")).y, 1.25);
    }

    void keyButtonsCreateCurveKeys() {
        const QString key = QStringLiteral("key_ring.alpha_view");
        session()->setCurrentFrame(1);
        QCOMPARE(keyState(key), QStringLiteral("none"));
        QTest::mouseClick(widget<QToolButton>(key), Qt::LeftButton);
        const glint::Curve* c = session()->document().curve("ring", "alpha_view");
        QVERIFY(c);
        QCOMPARE(c->size(), std::size_t(1));
        QCOMPARE(c->key(0).time, 1.0);
        QCOMPARE(c->key(0).value, 1.0);
        QCOMPARE(keyState(key), QStringLiteral("keyed"));

        session()->setCurrentFrame(10);
        QCOMPARE(keyState(key), QStringLiteral("animated"));
        auto* spin = widget<QDoubleSpinBox>(QStringLiteral("spin_ring.alpha_view"));
        spin->setValue(0.4);   // between keys: changed, not keyed yet
        QCOMPARE(keyState(key), QStringLiteral("changed"));
        QCOMPARE(session()->document().curve("ring", "alpha_view")->size(), std::size_t(1));
        QCOMPARE(session()->displayedDocument().channelValue("ring", "alpha_view", 10.0), 0.4);
        QTest::mouseClick(widget<QToolButton>(key), Qt::LeftButton);
        c = session()->document().curve("ring", "alpha_view");
        QCOMPARE(c->size(), std::size_t(2));
        QCOMPARE(c->key(1).time, 10.0);
        QCOMPARE(c->key(1).value, 0.4);
        QCOMPARE(keyState(key), QStringLiteral("keyed"));
        QVERIFY(session()->pendingValues().empty());

        // Editing at a keyed frame moves that key.
        spin->setValue(0.5);
        QCOMPARE(session()->document().curve("ring", "alpha_view")->key(1).value, 0.5);

        // A changed value is dropped when the frame changes.
        session()->setCurrentFrame(20);
        spin->setValue(0.9);
        QCOMPARE(keyState(key), QStringLiteral("changed"));
        session()->setCurrentFrame(21);
        QCOMPARE(keyState(key), QStringLiteral("animated"));
        QCOMPARE(session()->document().curve("ring", "alpha_view")->size(), std::size_t(2));

        // Clicking at a keyed frame removes the key; undo brings it back.
        session()->setCurrentFrame(10);
        const Document two = session()->document();
        QTest::mouseClick(widget<QToolButton>(key), Qt::LeftButton);
        QCOMPARE(session()->document().curve("ring", "alpha_view")->size(), std::size_t(1));
        QCOMPARE(keyState(key), QStringLiteral("animated"));
        session()->undoStack()->undo();
        QVERIFY(session()->document() == two);

        // A colour keys all three components.
        QTest::mouseClick(widget<QToolButton>(QStringLiteral("key_ring.color")), Qt::LeftButton);
        for (const char* ch : {"color.r", "color.g", "color.b"}) {
            const glint::Curve* cc = session()->document().curve("ring", ch);
            QVERIFY(cc && cc->size() == 1 && cc->key(0).time == 10.0);
        }
        QCOMPARE(keyState(QStringLiteral("key_ring.color")), QStringLiteral("keyed"));
        QCOMPARE(session()->document().curve("ring", "color.g")->key(0).value, 0.96);
    }
};

GLINT_GUI_TEST_MAIN(InspectorTest)
#include "test_inspector.moc"
