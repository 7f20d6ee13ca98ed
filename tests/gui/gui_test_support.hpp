#pragma once
// Helpers shared by the Studio's Qt Test programs: the GL surface format and a private
// settings folder set before QApplication, data folders, and a window in a known state.

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include <QApplication>
#include <QDir>
#include <QImage>
#include <QSurfaceFormat>
#include <QTest>

#include "glint/ui/preview/gl_driver_pin.hpp"
#include "glint/ui/main_window.hpp"

namespace glint::test {

// Pixels whose RGB differ by more than a rounding step (6 over the three channels);
// -1 for images of different sizes.
inline int differingPixels(const QImage& a, const QImage& b) {
    if (a.size() != b.size()) return -1;
    const QImage x = a.convertToFormat(QImage::Format_RGBA8888), y = b.convertToFormat(QImage::Format_RGBA8888);
    int n = 0;
    for (int r = 0; r < x.height(); ++r) {
        const uchar* p = x.constScanLine(r);
        const uchar* q = y.constScanLine(r);
        for (int c = 0; c < x.width() * 4; c += 4)
            if (std::abs(p[c] - q[c]) + std::abs(p[c + 1] - q[c + 1]) + std::abs(p[c + 2] - q[c + 2]) > 6) ++n;
    }
    return n;
}

inline std::filesystem::path dataDir() { return GLINT_TEST_DATA_DIR; }
inline std::filesystem::path resourceDir() { return GLINT_RESOURCE_DIR; }
inline QString cliPath() { return QStringLiteral(GLINT_CLI_PATH); }

// A fresh, empty folder under the build tree's test folder.
inline std::filesystem::path scratchDir(const std::string& name) {
    auto p = std::filesystem::path(GLINT_SCRATCH_DIR) / name;
    std::filesystem::remove_all(p);
    std::filesystem::create_directories(p);
    return p;
}

inline QString qpath(const std::filesystem::path& p) { return QString::fromStdString(p.string()); }

// Before QApplication: the renderer's GL 4.1 core format, and settings (recent files,
// layout) in a private folder instead of the user's.
inline void setUpGuiTestProcess() {
    QSurfaceFormat format;
    format.setVersion(4, 1);
    format.setProfile(QSurfaceFormat::CoreProfile);
    format.setDepthBufferSize(24);
    QSurfaceFormat::setDefaultFormat(format);
    const auto config = std::filesystem::path(GLINT_SCRATCH_DIR) / "gui-config";
    std::filesystem::create_directories(config);
    qputenv("XDG_CONFIG_HOME", QByteArray::fromStdString(config.string()));
    qputenv("XDG_DATA_HOME", QByteArray::fromStdString(config.string()));
}

inline std::unique_ptr<ui::MainWindow> makeWindow(const QString& recoveryDir = {}) {
    ui::MainWindow::Options o;
    o.resourceDir = qpath(resourceDir());
    o.persistLayout = false;
    o.autosave = false;
    o.docDir = QStringLiteral(GLINT_DOC_DIR);
    o.recoveryDir = recoveryDir.isEmpty() ? qpath(std::filesystem::path(GLINT_SCRATCH_DIR) / "recovery") : recoveryDir;
    auto w = std::make_unique<ui::MainWindow>(o);
    w->resize(1200, 760);
    return w;
}

}  // namespace glint::test

// main() for a Qt Test class with the set-up above.
#define GLINT_GUI_TEST_MAIN(TestClass)                 \
    int main(int argc, char** argv) {                  \
        glint::test::setUpGuiTestProcess();            \
        QApplication app(argc, argv);                  \
        app.setAttribute(Qt::AA_Use96Dpi, true);       \
        TestClass tc;                                  \
        const int rc = QTest::qExec(&tc, argc, argv);  \
        glint::ui::keepGlDriversLoaded();              \
        return rc;                                     \
    }
