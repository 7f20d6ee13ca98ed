// A character in the Studio (docs/characters.md, docs/studio.md): File ▸ Open Character…
// shows the tests' skinned glTF posed at the current frame, the timeline plays its
// animation, the Character panel lists its joints and sub-meshes with the automatic
// choices, and choosing the head or the hair there edits scene.head / scene.hair (undoable,
// saved with the preset, which glint render then follows).
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <QComboBox>
#include <QListWidget>
#include <QProcess>
#include <QSignalSpy>
#include <QtTest>
#include <nlohmann/json.hpp>

#include "../unit/character_fixture.hpp"
#include "glint/graph/bake_job.hpp"
#include "glint/graph/character_rig.hpp"
#include "glint/graph/preset.hpp"
#include "glint/ui/dialogs/engine_export_dialog.hpp"
#include "glint/ui/dialogs/export_dialog.hpp"
#include "glint/ui/document/document_session.hpp"
#include "glint/ui/inspector/character_panel.hpp"
#include "glint/ui/preview/preview_widget.hpp"
#include "gui_test_support.hpp"

namespace fs = std::filesystem;

namespace {

std::string fileBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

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

    // File ▸ Export to Engine and File ▸ Export on a saved preset whose character has a head
    // write what glint export and glint bake write: O (the hair's centre in the head's frame)
    // and the head as the model frame, from the session's rig as from the command line's.
    void exportsOnTheCharacterEqualTheCommandLine() {
        const fs::path dir = glint::test::scratchDir("gui_character_export");
        glint::test::writeTestCharacter(dir, "kit");
        const fs::path preset = dir / "head.json";
        std::ofstream(preset, std::ios::binary) << glint::test::testCharacterPreset("kit.glb", 1.0, R"({"head": "Head"})");
        QVERIFY(window_->openPreset(glint::test::qpath(preset)));
        QVERIFY(session()->rig() != nullptr && session()->rig()->headNode().has_value());
        const auto cli = [](const QStringList& args) {
            QProcess p;
            p.start(glint::test::cliPath(), args);
            if (!p.waitForFinished(-1)) return -1;
            if (p.exitCode() != 0) qWarning() << p.readAllStandardError();
            return p.exitCode();
        };
        glint::ui::EngineExportDialog* engine = window_->engineExportDialog();
        engine->setTarget(QStringLiteral("glsl"));
        engine->setFrames(QStringLiteral("1,12"));
        engine->setFolder(glint::test::qpath(dir / "studio_pkg"));
        QVERIFY2(engine->exportPackage(), qPrintable(engine->lastError()));
        QCOMPARE(cli({QStringLiteral("export"), glint::test::qpath(preset), QStringLiteral("--target"), QStringLiteral("glsl"),
                      QStringLiteral("--frames"), QStringLiteral("1,12"), QStringLiteral("--out"), glint::test::qpath(dir / "cli_pkg"),
                      QStringLiteral("-q")}),
                 0);
        const std::string params = fileBytes(dir / "studio_pkg" / "glint_params.json");
        QCOMPARE(params, fileBytes(dir / "cli_pkg" / "glint_params.json"));
        const auto j = nlohmann::json::parse(params);
        const glm::dvec3 o = session()->rig()->defaultOrigin();
        QVERIFY(std::abs(j["frames"][1]["origin"][1].get<double>() - o.y) < 1e-9);

        // The bake of the saved file (the dialog bakes it as glint bake does).
        QVERIFY(session()->savedFileIsAsShown());
        glint::ui::ExportDialog* bake = window_->exportDialog();
        glint::BakeJob job;
        job.size = 16;
        job.frames = {1, 12};
        job.layout = glint::CubeLayout::HCross;
        bake->setJob(job, glint::test::qpath(dir / "studio_bake"), QStringLiteral("c.####.png"));
        QSignalSpy finished(bake, &glint::ui::ExportDialog::bakeFinished);
        QVERIFY(bake->start());
        bake->wait();
        QCOMPARE(finished.count(), 1);
        QCOMPARE(finished.at(0).at(0).toBool(), true);
        QCOMPARE(cli({QStringLiteral("bake"), glint::test::qpath(preset), QStringLiteral("--size"), QStringLiteral("16"),
                      QStringLiteral("--frames"), QStringLiteral("1,12"), QStringLiteral("--layout"), QStringLiteral("hcross"),
                      QStringLiteral("--out"), glint::test::qpath(dir / "cli_bake" / "c.####.png"), QStringLiteral("-q")}),
                 0);
        for (const char* f : {"c.0001.png", "c.0012.png"})
            if (fileBytes(dir / "studio_bake" / f) != fileBytes(dir / "cli_bake" / f))
                QFAIL((std::string("differs from glint bake's: ") + f).c_str());
        QVERIFY(fileBytes(dir / "cli_bake" / "c.0001.png") != fileBytes(dir / "cli_bake" / "c.0012.png"));

        // Edited and not saved: the dialog bakes a snapshot (O written out) as glint bake bakes
        // that snapshot, the head still the model frame.
        session()->edit(QStringLiteral("alpha"), [](glint::Document& d) { d.setParam("ring", "alpha_view", 0.5); });
        QVERIFY(!bake->bakesSavedFile());
        bake->setJob(job, glint::test::qpath(dir / "studio_snap"), QStringLiteral("c.####.png"));
        QVERIFY(bake->start());
        bake->wait();
        QCOMPARE(finished.count(), 2);
        QCOMPARE(finished.at(1).at(0).toBool(), true);
        const QString snapshot = bake->bakePresetPath();
        QVERIFY(fs::exists(snapshot.toStdString()));
        QCOMPARE(cli({QStringLiteral("bake"), snapshot, QStringLiteral("--size"), QStringLiteral("16"), QStringLiteral("--frames"),
                      QStringLiteral("1,12"), QStringLiteral("--layout"), QStringLiteral("hcross"), QStringLiteral("--out"),
                      glint::test::qpath(dir / "cli_snap" / "c.####.png"), QStringLiteral("-q"), QStringLiteral("--asset-path"),
                      glint::test::qpath(dir)}),
                 0);
        for (const char* f : {"c.0001.png", "c.0012.png"})
            if (fileBytes(dir / "studio_snap" / f) != fileBytes(dir / "cli_snap" / f))
                QFAIL((std::string("the snapshot's bake differs from glint bake's: ") + f).c_str());
    }
};

GLINT_GUI_TEST_MAIN(CharacterTest)
#include "test_character.moc"
