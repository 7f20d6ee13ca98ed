// Files: save and reopen round-trips, bad presets and meshes show an error naming the
// file and the place and keep the open document, drag and drop, autosave and recovery.
#include <filesystem>
#include <fstream>

#include <QMessageBox>
#include <QUrl>
#include <QtTest>

#include <signal.h>

#include "glint/graph/preset.hpp"
#include "glint/ui/document/document_session.hpp"
#include "gui_test_support.hpp"

using glint::Document;
namespace fs = std::filesystem;

class FilesTest : public QObject {
    Q_OBJECT

    std::unique_ptr<glint::ui::MainWindow> window_;
    glint::ui::DocumentSession* session() { return window_->session(); }

    QMessageBox* visibleError() {
        for (QMessageBox* b : window_->findChildren<QMessageBox*>(QStringLiteral("errorDialog")))
            if (b->isVisible()) return b;
        return nullptr;
    }
    void closeErrors() {
        for (QMessageBox* b : window_->findChildren<QMessageBox*>(QStringLiteral("errorDialog"))) b->close();
        QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
    }

private slots:
    void init() {
        window_ = glint::test::makeWindow();
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        QVERIFY(window_->loadSample());
    }
    void cleanup() { window_.reset(); }

    void firstRunIsTheSample() {
        QCOMPARE(session()->document().name, std::string("angel ring"));
        QVERIFY(session()->mesh() != nullptr);
        QVERIFY(session()->filePath().isEmpty());   // Save never overwrites the bundled file
        QCOMPARE(session()->currentNode(), QStringLiteral("ring"));
    }

    void saveAndReopenRoundTrips() {
        session()->edit(QStringLiteral("edit"), [](Document& d) {
            d.setParam("ring", "alpha_view", 0.3);
            d.setKey("ring", "beta_view", 5.0, 0.5);
        });
        const fs::path dir = glint::test::scratchDir("roundtrip") / "sub";
        fs::create_directories(dir);
        const QString path = glint::test::qpath(dir / "ring.json");
        QVERIFY(session()->isModified());
        QVERIFY(window_->saveTo(path));
        QVERIFY(!session()->isModified());
        QCOMPARE(session()->filePath(), QFileInfo(path).absoluteFilePath());
        const Document saved = session()->document();
        // The mesh path is relative to the preset's folder and names the same file.
        QVERIFY(saved.mesh && fs::path(*saved.mesh).is_relative());
        QVERIFY(fs::equivalent(glint::resolveMeshPath(saved, path.toStdString()), glint::test::resourceDir() / "hair_sample.obj"));
        QVERIFY(glint::loadPreset(path.toStdString()) == saved);

        auto other = glint::test::makeWindow();
        QVERIFY(other->openPreset(path));
        QVERIFY(other->session()->document() == saved);
        QVERIFY(other->session()->mesh() != nullptr);
        QVERIFY(!other->session()->isModified());
        QCOMPARE(other->recentFiles().front(), QFileInfo(path).absoluteFilePath());

        // A failed save (no such folder) says so and keeps the document modified.
        session()->edit(QStringLiteral("edit"), [](Document& d) { d.setParam("ring", "alpha_view", 0.4); });
        QVERIFY(!window_->saveTo(QStringLiteral("/nonexistent-folder/x.json")));
        QVERIFY(window_->lastError().contains(QStringLiteral("/nonexistent-folder/x.json")));
        QVERIFY(session()->isModified());
        closeErrors();
    }

    void badPresetShowsErrorAndKeepsDocument() {
        session()->edit(QStringLiteral("edit"), [](Document& d) { d.setParam("ring", "alpha_view", 0.7); });
        const Document before = session()->document();
        const int index = session()->undoStack()->index();
        const QString bad = glint::test::qpath(glint::test::dataDir() / "presets" / "bad_trailing_comma.json");
        QVERIFY(!window_->openPreset(bad));
        QVERIFY(session()->document() == before);
        QCOMPARE(session()->undoStack()->index(), index);
        QVERIFY(session()->isModified());
        QVERIFY(session()->filePath().isEmpty());
        QMessageBox* box = visibleError();
        QVERIFY(box);
        QVERIFY(box->text().contains(QStringLiteral("bad_trailing_comma.json")));
        QVERIFY(box->text().contains(QStringLiteral("line 5, column 1")));   // where
        closeErrors();

        // Every problem of a preset is listed, each with its JSON path.
        const QString many = glint::test::qpath(glint::test::dataDir() / "presets" / "bad_many.json");
        QVERIFY(!window_->openPreset(many));
        QVERIFY(window_->lastError().contains(QStringLiteral("nodes[0].params.softness: must be in [0, 0.5], got 0.9")));
        QVERIFY(window_->lastError().count(QStringLiteral("bad_many.json:")) >= 13);
        QVERIFY(session()->document() == before);
        closeErrors();

        // A mesh that can't be read: imported nothing, the mesh on show stays.
        const std::size_t vertices = session()->mesh()->vertexCount();
        QVERIFY(!window_->importMesh(glint::test::qpath(glint::test::dataDir() / "meshes" / "garbage.obj")));
        QVERIFY(window_->lastError().contains(QStringLiteral("garbage.obj")));
        QCOMPARE(session()->mesh()->vertexCount(), vertices);
        QVERIFY(session()->document() == before);
        closeErrors();

        // Import Mesh, then undo: the document and the mesh on show both go back.
        const QString shown = session()->meshPath();
        const QString cube = QStringLiteral("/usr/share/assimp/models/OBJ/box.obj");   // assimp-testmodels
        QVERIFY2(QFileInfo::exists(cube), "assimp-testmodels missing: run scripts/setup-deps.sh");
        {
            QVERIFY(window_->importMesh(cube));
            QCOMPARE(session()->meshPath(), QFileInfo(cube).absoluteFilePath());
            session()->undoStack()->undo();
            QTRY_COMPARE(QFileInfo(session()->meshPath()).absoluteFilePath(), QFileInfo(shown).absoluteFilePath());
            QCOMPARE(session()->mesh()->vertexCount(), vertices);
            session()->undoStack()->redo();
            QTRY_COMPARE(session()->meshPath(), QFileInfo(cube).absoluteFilePath());
            session()->undoStack()->undo();
            QTRY_COMPARE(QFileInfo(session()->meshPath()).absoluteFilePath(), QFileInfo(shown).absoluteFilePath());
            QVERIFY(session()->document() == before);
        }

        // A missing file.
        QVERIFY(!window_->openPreset(QStringLiteral("/no/such/preset.json")));
        QVERIFY(window_->lastError().contains(QStringLiteral("/no/such/preset.json")));
        QVERIFY(session()->document() == before);
        closeErrors();
    }

    void dropOpensPresetsAndMeshes() {
        const QString preset = glint::test::qpath(glint::test::dataDir() / "presets" / "two_layers.json");
        QVERIFY(window_->openDropped({QUrl::fromLocalFile(preset)}));
        QCOMPARE(session()->filePath(), QFileInfo(preset).absoluteFilePath());
        QVERIFY(session()->document() == glint::loadPreset(preset.toStdString()));
        // Its mesh isn't beside it: opened anyway, with a warning naming the missing file.
        QVERIFY(window_->lastError().contains(QStringLiteral("presets/hair_sample.obj")));
        QVERIFY(session()->mesh() != nullptr);   // the sample's mesh stays on show
        closeErrors();
        const QString mesh = glint::test::qpath(glint::test::resourceDir() / "hair_sample.obj");
        QVERIFY(window_->openDropped({QUrl::fromLocalFile(mesh)}));
        QCOMPARE(session()->meshPath(), QFileInfo(mesh).absoluteFilePath());
        QVERIFY(session()->document().mesh.has_value());
    }

    void autosaveAndRecovery() {
        const fs::path dir = glint::test::scratchDir("recovery");
        auto crashed = glint::test::makeWindow(glint::test::qpath(dir));
        QVERIFY(crashed->loadSample());
        crashed->session()->edit(QStringLiteral("edit"), [](Document& d) { d.setParam("ring", "alpha_view", 0.65); });
        const Document edited = crashed->session()->document();
        QVERIFY(crashed->writeAutosave());
        QVERIFY(QFileInfo::exists(crashed->autosavePath()));
        // Pretend its process died: a recovery file under a pid that isn't running.
        long dead = 999999;
        while (::kill(static_cast<pid_t>(dead), 0) == 0) ++dead;
        const QString moved = glint::test::qpath(dir / ("autosave-" + std::to_string(dead) + ".json"));
        QVERIFY(QFile::rename(crashed->autosavePath(), moved));
        QVERIFY(QFile::rename(crashed->autosavePath() + QStringLiteral(".info"), moved + QStringLiteral(".info")));
        crashed.reset();

        auto fresh = glint::test::makeWindow(glint::test::qpath(dir));
        const QStringList found = fresh->findRecoveryFiles();
        QCOMPARE(found, QStringList{moved});
        QVERIFY(fresh->recoverFrom(moved));
        const Document& got = fresh->session()->document();
        QCOMPARE(std::get<double>(*got.param("ring", "alpha_view")), 0.65);
        QVERIFY(got.nodes() == edited.nodes());
        QVERIFY(fresh->session()->isModified());
        QVERIFY(fresh->session()->mesh() != nullptr);
        QVERIFY(!QFileInfo::exists(moved));
        QVERIFY(fresh->findRecoveryFiles().isEmpty());
    }
};

GLINT_GUI_TEST_MAIN(FilesTest)
#include "test_files.moc"
