// glint-studio: the Qt authoring app (docs/studio.md).
//
//   glint-studio [FILE]                    FILE: a preset (.json) or a mesh to import
//   glint-studio [FILE] --screenshot OUT.png [--size WxH]
//                                          renders the window once everything is drawn,
//                                          saves it as PNG and exits (0 ok, 1 failure)
// With no FILE, the bundled hair sample opens with its angel-ring preset.
#include <cstdio>

#include <QApplication>
#include <QByteArray>
#include <QCoreApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QFileInfo>
#include <QSurfaceFormat>
#include <QTimer>

#include "glint/ui/preview/gl_driver_pin.hpp"
#include "glint/ui/main_window.hpp"
#include "glint/ui/style.hpp"

namespace {

// The bundled resources: installed (bin/../share/glint), beside the build tree's
// executable (build/app/studio -> build/resources), else where the build put them.
QString resourceDir() {
    const QDir bin(QCoreApplication::applicationDirPath());
    for (const QString& rel : {QStringLiteral(GLINT_STUDIO_INSTALLED_RESOURCE_RELDIR), QStringLiteral(GLINT_STUDIO_RESOURCE_RELDIR)}) {
        const QString dir = bin.filePath(rel);
        if (QFileInfo::exists(QDir(dir).filePath(QStringLiteral("angel_ring.json")))) return QDir::cleanPath(dir);
    }
    return QStringLiteral(GLINT_STUDIO_RESOURCE_DIR);
}

// The user guide's folder: installed (bin/../share/doc/glint), else the source tree's docs/.
QString docDir() {
    const QString installed = QDir(QCoreApplication::applicationDirPath()).filePath(QStringLiteral(GLINT_STUDIO_INSTALLED_DOC_RELDIR));
    if (QFileInfo::exists(QDir(installed).filePath(QStringLiteral("studio.md")))) return QDir::cleanPath(installed);
    return QStringLiteral(GLINT_STUDIO_SOURCE_DOC_DIR);
}

}  // namespace

// The command line, the same for --help without a display and for the Studio itself.
struct CommandLine {
    QCommandLineParser parser;
    QCommandLineOption shot{QStringLiteral("screenshot"), QStringLiteral("Save the window as PNG and exit"), QStringLiteral("OUT.png")};
    QCommandLineOption size{QStringLiteral("size"), QStringLiteral("Window size for --screenshot (default 1480x900)"),
                            QStringLiteral("WxH")};
    CommandLine() {
        parser.setApplicationDescription(QStringLiteral("Glint Studio: draw stylized hair highlights and bake them."));
        parser.addHelpOption();
        parser.addVersionOption();
        parser.addPositionalArgument(QStringLiteral("file"), QStringLiteral("A preset (.json) or a mesh to open"),
                                     QStringLiteral("[FILE]"));
        parser.addOption(shot);
        parser.addOption(size);
    }
};

void nameApplication() {
    QCoreApplication::setApplicationName(QStringLiteral("Glint Studio"));
    QCoreApplication::setOrganizationName(QStringLiteral("Glint"));
    QCoreApplication::setApplicationVersion(QStringLiteral(GLINT_VERSION));
}

int main(int argc, char** argv) {
    // --help and --version need no display: answered before the GUI starts.
    for (int i = 1; i < argc; ++i) {
        const QByteArray a(argv[i]);
        if (a == "-h" || a == "--help" || a == "-?" || a == "--help-all" || a == "-v" || a == "--version") {
            QCoreApplication core(argc, argv);
            nameApplication();
            CommandLine cli;
            cli.parser.process(core);   // prints and exits
            return 0;
        }
    }
    // The renderer needs OpenGL 4.1 core; every context of the app shares this format.
    QSurfaceFormat format;
    format.setVersion(4, 1);
    format.setProfile(QSurfaceFormat::CoreProfile);
    format.setDepthBufferSize(24);
    format.setStencilBufferSize(8);
    QSurfaceFormat::setDefaultFormat(format);
    QApplication::setAttribute(Qt::AA_ShareOpenGLContexts);

    QApplication app(argc, argv);
    nameApplication();
    QApplication::setDesktopFileName(QStringLiteral("glint-studio"));
    glint::ui::applyStudioStyle(app);

    CommandLine commandLine;
    QCommandLineParser& cli = commandLine.parser;
    const QCommandLineOption& shot = commandLine.shot;
    const QCommandLineOption& size = commandLine.size;
    cli.process(app);

    const bool screenshot = cli.isSet(shot);
    glint::ui::MainWindow::Options options;
    options.resourceDir = resourceDir();
    options.docDir = docDir();
    options.persistLayout = !screenshot;
    options.autosave = !screenshot;
    glint::ui::MainWindow window(options);

    const QStringList files = cli.positionalArguments();
    bool opened = true;
    if (!files.isEmpty()) opened = window.openFile(files.front());
    else opened = window.loadSample();

    if (screenshot) {
        if (cli.isSet(size)) {
            const QStringList wh = cli.value(size).split(QLatin1Char('x'));
            if (wh.size() == 2) window.resize(wh[0].toInt(), wh[1].toInt());
        }
        window.show();
        QDir().mkpath(QFileInfo(cli.value(shot)).absolutePath());
        const bool saved = window.saveScreenshot(cli.value(shot));
        glint::ui::keepGlDriversLoaded();   // for the leak checker of the sanitizer test pass
        if (!saved) {
            std::fprintf(stderr, "glint-studio: cannot write %s\n", qPrintable(cli.value(shot)));
            return 1;
        }
        if (!opened) std::fprintf(stderr, "glint-studio: %s\n", qPrintable(window.lastError()));
        return opened ? 0 : 1;
    }

    window.show();
    QTimer::singleShot(0, &window, [&window] { window.offerRecovery(); });
    const int rc = app.exec();
    glint::ui::keepGlDriversLoaded();
    return rc;
}
