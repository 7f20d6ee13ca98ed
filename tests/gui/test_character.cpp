// A character in the Studio (docs/characters.md, docs/studio.md): File ▸ Open Character…
// shows the tests' skinned glTF posed at the current frame, the timeline plays its
// animation, the Character panel lists its joints and sub-meshes with the automatic
// choices, and choosing the head or the hair there edits scene.head / scene.hair (undoable,
// saved with the preset, which glint render then follows).
#include <filesystem>

#include <QComboBox>
#include <QListWidget>
#include <QtTest>

#include "../unit/character_fixture.hpp"
#include "glint/graph/character_rig.hpp"
#include "glint/graph/preset.hpp"
#include "glint/ui/document/document_session.hpp"
#include "glint/ui/inspector/character_panel.hpp"
#include "glint/ui/preview/preview_widget.hpp"
#include "gui_test_support.hpp"

namespace fs = std::filesystem;

class CharacterTest : public QObject {
    Q_OBJECT

    std::unique_ptr<glint::ui::MainWindow> window_;
    glint::ui::DocumentSession* session() { return window_->session(); }
    glint::ui::CharacterPanel* panel() { return window_->findChild<glint::ui::CharacterPanel*>(QStringLiteral("characterPanel")); }
    fs::path dir_;
    fs::path vrm_;

private slots:
    void initTestCase() {
        dir_ = glint::test::scratchDir("gui_character");
        const fs::path glb = glint::test::writeTestCharacter(dir_, "kit");
        vrm_ = dir_ / "kit.vrm";
        glint::test::writeVrmCopy(glb, vrm_, 1);
    }
    void init() {
        window_ = glint::test::makeWindow();
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        QVERIFY(window_->loadSample());
    }
    void cleanup() { window_.reset(); }

    void openCharacterShowsItPosedAndItsChoices() {
        QVERIFY(window_->openCharacter(glint::test::qpath(vrm_)));
        const glint::Character* c = session()->character();
        QVERIFY(c != nullptr);
        QVERIFY(c->isSkinned());
        const glint::CharacterRig* rig = session()->rig();
        QVERIFY(rig != nullptr);
        QCOMPARE(rig->headName(), std::string("Head"));   // the VRM humanoid's head, by itself
        QVERIFY(session()->drawsDeformed());
        // The timeline gets the character's keyed frames (the sample had none of its own).
        QCOMPARE(session()->document().frameRange().end, 24);
        QVERIFY(session()->document().mesh.has_value());
        // The panel: the automatic head first, every joint, the hair ticked.
        QComboBox* head = panel()->headList();
        QVERIFY(head->itemText(0).contains(QStringLiteral("automatic: Head")));
        QCOMPARE(head->count(), 1 + 11);
        QListWidget* hair = panel()->hairList();
        QCOMPARE(hair->count(), 3);
        QCOMPARE(hair->item(2)->checkState(), Qt::Checked);
        QCOMPARE(hair->item(0)->checkState(), Qt::Unchecked);
        // O rides the head: the evaluation's model frame is the head's at each frame.
        session()->setCurrentFrame(12.0);
        const glint::Evaluated e = session()->evaluateNow();
        const glm::dmat4 m = rig->modelAt(12.0);
        QVERIFY(glm::length(glm::dvec3(e.sceneState.model[2]) - glm::dvec3(m[2])) < 1e-9);
        QVERIFY(std::abs(std::atan2(m[2].x, m[2].z) * 180.0 / 3.14159265358979323846 - 59.9) < 0.2);
        QVERIFY(!session()->deformationNow(e).empty());
        // The preview draws frames 1 and 12 differently (the head has turned).
        glint::ui::PreviewWidget* pv = window_->findChild<glint::ui::PreviewWidget*>();
        QVERIFY(pv != nullptr);
        session()->setCurrentFrame(1.0);
        const QImage a = pv->grabFramebuffer();
        session()->setCurrentFrame(12.0);
        const QImage b = pv->grabFramebuffer();
        QVERIFY(glint::test::differingPixels(a, b) > 50);
    }

    void choosingHeadAndHairEditsTheScene() {
        QVERIFY(window_->openCharacter(glint::test::qpath(vrm_)));
        QComboBox* head = panel()->headList();
        const int neck = head->findText(QStringLiteral("Neck"));
        QVERIFY(neck > 0);
        head->setCurrentIndex(neck);
        emit head->activated(neck);
        QCOMPARE(session()->document().scene.head, std::optional<std::string>("Neck"));
        QCOMPARE(session()->rig()->headName(), std::string("Neck"));
        // Tick the face too: scene.hair names both.
        QListWidget* hair = panel()->hairList();
        hair->item(1)->setCheckState(Qt::Checked);
        QCOMPARE(session()->document().scene.hair, std::optional<std::string>("Face, Hair"));
        QCOMPARE(session()->rig()->hair(), (std::vector<std::size_t>{1, 2}));
        // Undo gives the automatic hair back; saved, the preset keeps the head (version 4).
        session()->undoStack()->undo();
        QVERIFY(!session()->document().scene.hair.has_value());
        const QString saved = glint::test::qpath(dir_ / "kit.json");
        QVERIFY(window_->saveTo(saved));
        const glint::Document back = glint::loadPreset(saved.toStdString());
        QCOMPARE(back.scene.head, std::optional<std::string>("Neck"));
    }
};

GLINT_GUI_TEST_MAIN(CharacterTest)
#include "test_character.moc"
