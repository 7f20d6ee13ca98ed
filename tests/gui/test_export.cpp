// Export: the dialog's bake equals `glint bake` with the same settings byte for byte,
// runs in the background with progress and Cancel, and bad settings write nothing.
#include <filesystem>
#include <fstream>
#include <iterator>

#include <QProcess>
#include <QSignalSpy>
#include <QtTest>

#include "glint/graph/bake_job.hpp"
#include "glint/ui/document/document_session.hpp"
#include "glint/ui/dialogs/engine_export_dialog.hpp"
#include "glint/ui/dialogs/export_dialog.hpp"
#include "gui_test_support.hpp"

namespace fs = std::filesystem;

namespace {

std::string bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> listing(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

// Every file under `dir`, relative, sorted.
std::vector<std::string> treeListing(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.is_regular_file()) names.push_back(fs::relative(e.path(), dir).generic_string());
    std::sort(names.begin(), names.end());
    return names;
}

}  // namespace

class ExportTest : public QObject {
    Q_OBJECT

    std::unique_ptr<glint::ui::MainWindow> window_;
    QString preset_;

    int cli(const QStringList& args) {
        QProcess p;
        p.start(glint::test::cliPath(), args);
        if (!p.waitForFinished(-1)) return -1;
        if (p.exitCode() != 0) qWarning() << p.readAllStandardError();
        return p.exitCode();
    }

    // Bakes with the dialog into dir/studio and with the CLI into dir/cli; the folders
    // must hold the same files with the same bytes.
    void compareWithCli(const std::string& name, const glint::BakeJob& job, const QString& pattern,
                        const QStringList& extraCliArgs) {
        const fs::path dir = glint::test::scratchDir("export_" + name);
        glint::ui::ExportDialog* dlg = window_->exportDialog();
        dlg->setJob(job, glint::test::qpath(dir / "studio"), pattern);
        QSignalSpy progressed(dlg, &glint::ui::ExportDialog::progressed);
        QSignalSpy finished(dlg, &glint::ui::ExportDialog::bakeFinished);
        QVERIFY(dlg->start());
        QVERIFY(dlg->isRunning() || finished.count() == 1);
        dlg->wait();
        QCOMPARE(finished.count(), 1);
        QCOMPARE(finished.at(0).at(0).toBool(), true);
        QCOMPARE(finished.at(0).at(1).toBool(), false);
        QCOMPARE(progressed.count(), static_cast<int>(job.frames.empty() ? 1 : job.frames.size()));

        QStringList args{QStringLiteral("bake"), preset_, QStringLiteral("--size"), QString::number(job.size),
                         QStringLiteral("--out"), glint::test::qpath(dir / "cli") + QStringLiteral("/") + pattern,
                         QStringLiteral("--progress"), QStringLiteral("none"), QStringLiteral("-q")};
        args << extraCliArgs;
        // A preset saved elsewhere names the sample's mesh outside its folder: the command
        // line reads it with --asset-path (docs/security.md), as the dialog's command says.
        args << QStringLiteral("--asset-path") << glint::test::qpath(glint::test::resourceDir());
        for (QString& a : args) a.replace(QStringLiteral("@DIR@"), glint::test::qpath(dir / "cli"));
        QCOMPARE(cli(args), 0);

        const auto studio = listing(dir / "studio"), reference = listing(dir / "cli");
        QVERIFY(!studio.empty());
        QCOMPARE(studio.size(), reference.size());
        QVERIFY(studio == reference);
        for (const std::string& f : studio) {
            if (bytes(dir / "studio" / f) != bytes(dir / "cli" / f)) QFAIL(("differs from the CLI's: " + f).c_str());
        }
        QCOMPARE(static_cast<std::size_t>(dlg->writtenFiles().size()), studio.size());
    }

private slots:
    void init() {
        window_ = glint::test::makeWindow();
        preset_ = glint::test::qpath(glint::test::resourceDir() / "angel_ring_animated.json");
        QVERIFY(window_->openPreset(preset_));
    }
    void cleanup() { window_.reset(); }

    void sequenceOfFacesEqualsCli() {
        glint::BakeJob job;
        job.frames = {1, 5, 9};
        job.size = 24;
        job.latlong = "ll.####.exr";
        job.preview = "pv.####.png";
        job.pngCompression = glint::PngCompression::Fast;
        compareWithCli("faces", job, QStringLiteral("ring_{face}.####.png"),
                       {QStringLiteral("--frames"), QStringLiteral("1-9x4"), QStringLiteral("--png-compression"),
                        QStringLiteral("fast"), QStringLiteral("--latlong"), QStringLiteral("@DIR@/ll.####.exr"),
                        QStringLiteral("--preview"), QStringLiteral("@DIR@/pv.####.png")});
        QVERIFY(window_->exportDialog()->commandLine().contains(QStringLiteral("--frames 1-9x4 --size 24")));
        QVERIFY(window_->exportDialog()->commandLine().contains(QStringLiteral("--png-compression fast")));
    }

    void exrCubeWithOverridesEqualsCli() {
        glint::BakeJob job;
        job.frames = {3, 4};
        job.size = 16;
        job.layout = glint::CubeLayout::ExrCube;
        job.depth = glint::SampleDepth::Float;
        job.eye = glm::dvec3(2.0, 1.5, 3.0);
        job.lightDirection = glm::dvec3(0.3, -1.0, -0.4);
        job.maskHeight = 64;
        job.threads = 1;
        compareWithCli("exrcube", job, QStringLiteral("ring.####.exr"),
                       {QStringLiteral("--frames"), QStringLiteral("3-4"), QStringLiteral("--layout"), QStringLiteral("exr-cube"),
                        QStringLiteral("--depth"), QStringLiteral("float"), QStringLiteral("--camera"), QStringLiteral("2,1.5,3"),
                        QStringLiteral("--light-dir"), QStringLiteral("0.3,-1,-0.4"), QStringLiteral("--mask-height"),
                        QStringLiteral("64"), QStringLiteral("--threads"), QStringLiteral("1")});
    }

    void editedDocumentBakesAsSaved() {
        // An unsaved edit is what the dialog bakes; saved, the CLI bakes the same bytes.
        window_->session()->edit(QStringLiteral("edit"), [](glint::Document& d) { d.setParam("ring", "alpha_light", 0.4); });
        const fs::path dir = glint::test::scratchDir("export_edited_preset");
        preset_ = glint::test::qpath(dir / "edited.json");
        QVERIFY(window_->saveTo(preset_));
        glint::BakeJob job;
        job.frames = {2};
        job.size = 16;
        job.layout = glint::CubeLayout::HCross;
        compareWithCli("saved", job, QStringLiteral("cross.####.png"),
                       {QStringLiteral("--frames"), QStringLiteral("2"), QStringLiteral("--layout"), QStringLiteral("hcross")});
    }

    // File ▸ Export to Engine writes what `glint export` writes from the saved file: for
    // Godot (whose demo project copies the preset's mesh) and for HLSL.
    void engineExportGodotEqualsCli() {
        const fs::path dir = glint::test::scratchDir("engine_export_godot");
        glint::ui::EngineExportDialog* dlg = window_->engineExportDialog();
        dlg->setTarget(QStringLiteral("godot"));
        dlg->setFrames(QStringLiteral("1,4"));
        dlg->setFolder(glint::test::qpath(dir / "studio"));
        QVERIFY2(dlg->exportPackage(), qPrintable(dlg->lastError()));
        QCOMPARE(cli({QStringLiteral("export"), preset_, QStringLiteral("--target"), QStringLiteral("godot"), QStringLiteral("--frames"),
                      QStringLiteral("1,4"), QStringLiteral("--out"), glint::test::qpath(dir / "cli"), QStringLiteral("-q")}),
                 0);
        const auto studio = treeListing(dir / "studio"), reference = treeListing(dir / "cli");
        // The add-on's highlight folder holds the shader (docs/engines/godot.md).
        QVERIFY(std::find_if(studio.begin(), studio.end(), [](const std::string& f) {
                    return f.rfind("addons/glint/highlights/", 0) == 0 && f.size() > 23 &&
                           f.compare(f.size() - 23, 23, "/glint_highlight.shader") == 0;
                }) != studio.end());
        QVERIFY(studio == reference);
        for (const std::string& f : studio)
            if (bytes(dir / "studio" / f) != bytes(dir / "cli" / f)) QFAIL(("differs from the CLI's: " + f).c_str());
    }

    void engineExportEqualsCli() {
        const fs::path dir = glint::test::scratchDir("engine_export");
        glint::ui::EngineExportDialog* dlg = window_->engineExportDialog();
        QVERIFY(dlg != nullptr);
        dlg->setTarget(QStringLiteral("hlsl"));
        dlg->setFrames(QStringLiteral("1-3"));
        dlg->setFolder(glint::test::qpath(dir / "studio"));
        QVERIFY2(dlg->exportPackage(), qPrintable(dlg->lastError()));
        QVERIFY(dlg->notice().contains(QStringLiteral("byte for byte")));
        const QString command = dlg->commandLine();
        QVERIFY(command.startsWith(QStringLiteral("glint export ") + preset_));
        QVERIFY(command.contains(QStringLiteral("--target hlsl")));
        QVERIFY(command.contains(QStringLiteral("--frames 1-3")));
        QCOMPARE(cli({QStringLiteral("export"), preset_, QStringLiteral("--target"), QStringLiteral("hlsl"), QStringLiteral("--frames"),
                      QStringLiteral("1-3"), QStringLiteral("--out"), glint::test::qpath(dir / "cli"), QStringLiteral("-q")}),
                 0);
        const auto studio = treeListing(dir / "studio"), reference = treeListing(dir / "cli");
        QVERIFY(studio.size() >= 5);
        QVERIFY(studio == reference);
        for (const std::string& f : studio)
            if (bytes(dir / "studio" / f) != bytes(dir / "cli" / f)) QFAIL(("differs from the CLI's: " + f).c_str());
        QCOMPARE(static_cast<std::size_t>(dlg->writtenFiles().size()), studio.size());
        dlg->show();
        QVERIFY(QTest::qWaitForWindowExposed(dlg));
        QVERIFY(dlg->grab().save(glint::test::qpath(dir / "dialog.png")));   // to look at
        dlg->hide();

        // Again into the same folder: refused unless Replace is ticked, and left as it was.
        const std::string params = bytes(dir / "studio" / "glint_params.json");
        dlg->setFrames(QStringLiteral("2"));
        QVERIFY(!dlg->exportPackage());
        QVERIFY(dlg->lastError().contains(QStringLiteral("not empty")));
        QCOMPARE(bytes(dir / "studio" / "glint_params.json"), params);
        dlg->setReplace(true);
        QVERIFY(dlg->commandLine().contains(QStringLiteral("--force")));
        QVERIFY2(dlg->exportPackage(), qPrintable(dlg->lastError()));
        QVERIFY(bytes(dir / "studio" / "glint_params.json") != params);

        // Baked mode for Blender: the frame's cube strip and the baked node group.
        dlg->setFolder(glint::test::qpath(dir / "baked"));
        dlg->setMode(QStringLiteral("baked"));
        dlg->setTarget(QStringLiteral("blender"));
        QVERIFY2(dlg->exportPackage(), qPrintable(dlg->lastError()));
        QVERIFY(fs::is_regular_file(dir / "baked" / "cubes" / "cube_0001.exr"));
        QVERIFY(dlg->commandLine().contains(QStringLiteral("--mode baked")));

        // Bad settings are refused with the reason, nothing written.
        dlg->setFolder(glint::test::qpath(dir / "bad_frames"));
        dlg->setFrames(QStringLiteral("9-3"));
        QVERIFY(!dlg->exportPackage());
        QVERIFY2(dlg->lastError().contains(QStringLiteral("descending")), qPrintable(dlg->lastError()));
        QVERIFY(!fs::exists(dir / "bad_frames"));
        dlg->setFrames(QStringLiteral("2"));

        // An unsaved edit: exported as shown, and the notice says the command differs.
        window_->session()->edit(QStringLiteral("edit"), [](glint::Document& d) { d.setParam("ring", "alpha_light", 0.4); });
        QVERIFY(!dlg->notice().contains(QStringLiteral("byte for byte")));
        QVERIFY(dlg->notice().contains(QStringLiteral("unsaved")));
    }

    void badSettingsWriteNothing() {
        const fs::path dir = glint::test::scratchDir("export_bad");
        glint::ui::ExportDialog* dlg = window_->exportDialog();
        glint::BakeJob job;
        job.size = 16;
        dlg->setJob(job, glint::test::qpath(dir / "out"), QStringLiteral("ring.####.png"));   // faces need {face}
        QVERIFY(!dlg->start());
        QVERIFY(dlg->lastError().contains(QStringLiteral("--out")));
        QVERIFY(dlg->lastError().contains(QStringLiteral("{face}")));
        QVERIFY(!fs::exists(dir / "out") || fs::is_empty(dir / "out"));
        dlg->setFrames(QStringLiteral("5-1"));
        dlg->setPattern(QStringLiteral("ring_{face}.####.png"));
        QVERIFY(!dlg->start());
        QVERIFY(dlg->lastError().contains(QStringLiteral("--frames")));
    }

    void cancelStopsTheBake() {
        const fs::path dir = glint::test::scratchDir("export_cancel");
        glint::ui::ExportDialog* dlg = window_->exportDialog();
        glint::BakeJob job;
        job.size = 48;
        job.threads = 1;
        for (int f = 1; f <= 400; ++f) job.frames.push_back(f);
        dlg->setJob(job, glint::test::qpath(dir), QStringLiteral("ring_{face}.####.png"));
        QSignalSpy finished(dlg, &glint::ui::ExportDialog::bakeFinished);
        QVERIFY(dlg->start());
        QVERIFY(dlg->isRunning());
        QCoreApplication::processEvents();   // the UI keeps running while it bakes
        dlg->cancel();
        dlg->wait();
        QCOMPARE(finished.count(), 1);
        QCOMPARE(finished.at(0).at(1).toBool(), true);   // cancelled
        const auto files = listing(dir);
        QVERIFY(files.size() < 400u * 6u);
        for (const std::string& f : files) QVERIFY(f.rfind(".tmp-") == std::string::npos && f[0] != '.');   // no temporaries left
    }
};

GLINT_GUI_TEST_MAIN(ExportTest)
#include "test_export.moc"
