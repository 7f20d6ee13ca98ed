// Glint Studio's main window (glint/ui/main_window.hpp).
#include "glint/ui/main_window.hpp"

#include <cmath>

#include <filesystem>
#include <map>

#include <signal.h>
#include <unistd.h>

#include <QAbstractButton>
#include <QAbstractSpinBox>
#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDesktopServices>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QInputDialog>
#include <QJsonDocument>
#include <QJsonObject>
#include <QKeyEvent>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QTextEdit>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QScreen>
#include <QSettings>
#include <QSpinBox>
#include <QStandardPaths>
#include <QStatusBar>
#include <QResizeEvent>
#include <QTextBlock>
#include <QTextBrowser>
#include <QTextCursor>
#include <QTextDocument>
#include <QTextFragment>
#include <QTextImageFormat>
#include <QTimer>
#include <QVBoxLayout>
#include <QUndoView>
#include <QUrl>

#include "glint/error.hpp"
#include "glint/graph/preset.hpp"
#include "glint/graph/character_rig.hpp"
#include "glint/io/character.hpp"
#include "glint/io/mesh.hpp"
#include "glint/ui/animation/animation_panels.hpp"
#include "glint/ui/document/document_helpers.hpp"
#include "glint/ui/document/document_session.hpp"
#include "glint/ui/dialogs/engine_export_dialog.hpp"
#include "glint/ui/dialogs/export_dialog.hpp"
#include "glint/ui/inspector/character_panel.hpp"
#include "glint/ui/inspector/inspector.hpp"
#include "glint/ui/inspector/pose_panel.hpp"
#include "glint/ui/preview/preview_widget.hpp"
#include "glint/ui/canvas/uv_canvas.hpp"

namespace fs = std::filesystem;

namespace glint::ui {

namespace {

constexpr int kMaxRecent = 10;

QSettings settings() { return QSettings(QStringLiteral("Glint"), QStringLiteral("Glint Studio")); }

bool isMeshFile(const QString& path) {
    const QString ext = QStringLiteral(".") + QFileInfo(path).suffix().toLower();
    for (const std::string& e : supportedMeshExtensions())
        if (ext == QString::fromStdString(e)) return true;
    return false;
}

// A new document: one empty highlight layer on a guide sphere, toon shaded.
Document starterDocument() {
    Document d;
    d.name = "untitled";
    d.addNode("highlight", std::string(node_types::kHighlight), glm::dvec2(0.0, 0.0));
    d.addNode("sphere", std::string(node_types::kGuideSphere), glm::dvec2(260.0, 0.0));
    d.addNode("shade", std::string(node_types::kToonShading), glm::dvec2(520.0, 0.0));
    d.setParams("highlight", {{"alpha_view", 1.0}, {"beta_view", 1.0}, {"dv_min", -0.25}, {"dv_max", 0.25}});
    d.connect({"highlight", "layer", "sphere", "layers"});
    d.connect({"sphere", "cubemap", "shade", "environment"});
    d.scene.camera.eye = {0.0, 1.9, 4.5};
    d.scene.light = Light::directional({-0.4, -0.6, -0.7});
    return d;
}

// The mesh path as the preset in `presetPath` should name it (relative to its folder).
std::string meshPathFor(const QString& meshFile, const QString& presetPath) {
    return ui::meshPathFor(meshFile.toStdString(), presetPath.toStdString());
}

// Keeps the window's single-key shortcuts (".", ",", Space, F, ...) away from a text or
// number field that has focus: there the key types (the field takes the ShortcutOverride),
// so typing 0.5 into a spin box doesn't step the frame. Space on a focused button presses it.
class FieldShortcutGuard : public QObject {
public:
    using QObject::QObject;
    bool eventFilter(QObject* watched, QEvent* event) override {
        if (event->type() == QEvent::KeyPress && static_cast<QKeyEvent*>(event)->key() == Qt::Key_Escape)
            return cancelTyping(watched);
        if (event->type() != QEvent::ShortcutOverride) return QObject::eventFilter(watched, event);
        auto* k = static_cast<QKeyEvent*>(event);
        if (k->modifiers() & (Qt::ControlModifier | Qt::AltModifier | Qt::MetaModifier)) return false;
        QWidget* w = QApplication::focusWidget();
        if (w == nullptr || watched != w) return false;
        const bool field = qobject_cast<QLineEdit*>(w) || qobject_cast<QAbstractSpinBox*>(w) ||
                           qobject_cast<QTextEdit*>(w) || qobject_cast<QPlainTextEdit*>(w) ||
                           (qobject_cast<QComboBox*>(w) && static_cast<QComboBox*>(w)->isEditable());
        const bool typing = !k->text().isEmpty() || k->key() == Qt::Key_Left || k->key() == Qt::Key_Right ||
                            k->key() == Qt::Key_Home || k->key() == Qt::Key_End || k->key() == Qt::Key_Delete ||
                            k->key() == Qt::Key_Backspace;
        const bool pressButton = qobject_cast<QAbstractButton*>(w) && k->key() == Qt::Key_Space;
        if (!((field && typing && k->key() != Qt::Key_Escape && k->key() != Qt::Key_Tab && k->key() != Qt::Key_Backtab) ||
              pressButton))
            return false;
        k->accept();
        return true;
    }

private:
    // Escape in a number field puts back the value it shows (the typed text is dropped,
    // not committed when the field loses focus).
    static bool cancelTyping(QObject* watched) {
        auto* box = qobject_cast<QDoubleSpinBox*>(watched);
        if (!box && watched) box = qobject_cast<QDoubleSpinBox*>(watched->parent());
        if (box) {
            if (auto* edit = box->findChild<QLineEdit*>()) {
                const QString shown = box->prefix() + box->textFromValue(box->value()) + box->suffix();
                if (edit->text() == shown) return false;   // nothing typed: Escape does what it does
                edit->setText(shown);
                edit->selectAll();
                return true;
            }
        }
        auto* spin = qobject_cast<QSpinBox*>(watched);
        if (!spin && watched) spin = qobject_cast<QSpinBox*>(watched->parent());
        if (spin) {
            if (auto* edit = spin->findChild<QLineEdit*>()) {
                const QString shown = spin->prefix() + QString::number(spin->value()) + spin->suffix();
                if (edit->text() == shown) return false;
                edit->setText(shown);
                edit->selectAll();
                return true;
            }
        }
        return false;
    }
};

// The user guide's browser: images no wider than the page (the guide's screenshots are
// wider than the window), kept in proportion; fitted again when the window resizes.
class GuideBrowser : public QTextBrowser {
public:
    using QTextBrowser::QTextBrowser;
    void fitImages() {
        QTextDocument* doc = document();
        const qreal maxWidth = std::max<qreal>(80.0, viewport()->width() - 2.0 * doc->documentMargin() - 8.0);
        std::vector<std::pair<std::pair<int, int>, QTextImageFormat>> changes;
        for (QTextBlock block = doc->begin(); block.isValid(); block = block.next())
            for (auto it = block.begin(); !it.atEnd(); ++it) {
                const QTextFragment f = it.fragment();
                if (!f.charFormat().isImageFormat()) continue;
                QTextImageFormat img = f.charFormat().toImageFormat();
                const QSize natural = naturalSize(QUrl(img.name()));
                if (natural.isEmpty()) continue;
                const qreal w = std::min<qreal>(natural.width(), maxWidth);
                if (std::abs(img.width() - w) < 0.5) continue;
                img.setWidth(w);
                img.setHeight(w * natural.height() / natural.width());
                changes.push_back({{f.position(), f.length()}, img});
            }
        for (const auto& [range, img] : changes) {
            QTextCursor c(doc);
            c.setPosition(range.first);
            c.setPosition(range.first + range.second, QTextCursor::KeepAnchor);
            c.setCharFormat(img);
        }
    }

protected:
    void resizeEvent(QResizeEvent* event) override {
        QTextBrowser::resizeEvent(event);
        fitImages();
    }

private:
    QSize naturalSize(const QUrl& url) {
        const auto it = sizes_.find(url.toString());
        if (it != sizes_.end()) return it->second;
        const QVariant v = loadResource(QTextDocument::ImageResource, source().resolved(url));
        QImage img;
        if (v.canConvert<QImage>()) img = v.value<QImage>();
        if (img.isNull() && v.canConvert<QByteArray>()) img = QImage::fromData(v.toByteArray());
        return sizes_[url.toString()] = img.size();
    }
    std::map<QString, QSize> sizes_;
};

}  // namespace

QString formatProblems(const std::exception& e) {
    if (const auto* in = dynamic_cast<const InputError*>(&e)) {
        QStringList lines;
        for (const Diagnostic& d : in->diagnostics()) lines << QString::fromStdString(d.format());
        return lines.join(QLatin1Char('\n'));
    }
    return QString::fromUtf8(e.what());
}

MainWindow::MainWindow(Options options, QWidget* parent)
    : QMainWindow(parent), options_(std::move(options)), session_(new DocumentSession(this)) {
    setObjectName(QStringLiteral("glintStudio"));
    setAcceptDrops(true);
    setDockNestingEnabled(true);
    setDockOptions(QMainWindow::AnimatedDocks | QMainWindow::AllowNestedDocks | QMainWindow::AllowTabbedDocks);
    setCorner(Qt::BottomLeftCorner, Qt::BottomDockWidgetArea);
    setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);

    // The preview is the central widget; everything else docks around it.
    previewPanel_ = new PreviewPanel(session_, this);
    setCentralWidget(previewPanel_);
    canvasPanel_ = new UvCanvasPanel(session_, this);
    canvasPanel_->setMinimumWidth(420);
    inspector_ = new Inspector(session_, this);
    inspector_->setMinimumWidth(340);
    history_ = new QUndoView(session_->undoStack(), this);
    history_->setObjectName(QStringLiteral("historyView"));
    history_->setEmptyLabel(tr("<opened>"));
    export_ = new ExportDialog(session_, this);
    engineExport_ = new EngineExportDialog(session_, this);
    connect(engineExport_, &EngineExportDialog::exported, this, [this](bool ok) {
        statusBar()->showMessage(ok ? tr("Exported the engine package (%n file(s))", nullptr,
                                         static_cast<int>(engineExport_->writtenFiles().size()))
                                    : tr("Engine export failed: %1").arg(engineExport_->lastError()),
                                 8000);
    });
    qApp->installEventFilter(new FieldShortcutGuard(this));

    buildMenus();
    makeDock(canvasPanel_, tr("UV Canvas"), QStringLiteral("uvCanvasDock"), Qt::LeftDockWidgetArea);
    makeDock(inspector_, tr("Inspector"), QStringLiteral("inspectorDock"), Qt::RightDockWidgetArea);
    historyDock_ = makeDock(history_, tr("History"), QStringLiteral("historyDock"), Qt::RightDockWidgetArea);
    historyDock_->hide();
    characterPanel_ = new CharacterPanel(session_, this);
    makeDock(characterPanel_, tr("Character"), QStringLiteral("characterDock"), Qt::RightDockWidgetArea);

    frameTime_ = new QLabel(tr("—"), this);
    frameTime_->setObjectName(QStringLiteral("frameTime"));
    // A fixed width: a text that grows by a digit would lay the window out again, which
    // resizes the preview and so draws another frame, for ever (issue 14).
    frameTime_->setFixedWidth(frameTime_->fontMetrics().horizontalAdvance(tr("frame 99999.9 ms")) + 8);
    frameTime_->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
    glInfo_ = new QLabel(tr("OpenGL: starting"), this);
    glInfo_->setObjectName(QStringLiteral("glInfo"));
    statusBar()->addPermanentWidget(frameTime_);
    statusBar()->addPermanentWidget(glInfo_);
    PreviewWidget* pv = previewPanel_->preview();
    // The frame time is shown twice a second, not per frame: a label changed with every
    // frame would compose the window once more after every frame (20 ms on llvmpipe).
    auto* frameTimeTimer = new QTimer(this);
    frameTimeTimer->setInterval(500);
    connect(frameTimeTimer, &QTimer::timeout, this, [this] {
        if (lastFrameMs_ > 0.0) frameTime_->setText(tr("frame %1 ms").arg(lastFrameMs_, 0, 'f', 1));
    });
    frameTimeTimer->start();
    connect(pv, &PreviewWidget::frameRendered, this, [this](double ms) { lastFrameMs_ = ms; });
    connect(previewPanel_, &PreviewPanel::fitRequested, this, [this] { fitCurrentLayer(); });
    if (auto* follows = findChild<QAction*>(QStringLiteral("followsViewAction")))
        connect(pv, &PreviewWidget::followsViewChanged, follows, [follows](bool on) { follows->setChecked(on); });
    if (auto* pose = findChild<QAction*>(QStringLiteral("poseToolAction")))
        connect(pv, &PreviewWidget::toolChanged, pose, [pose](PreviewTool t) { pose->setChecked(t == PreviewTool::Pose); });
    connect(pv, &PreviewWidget::contextReady, this, [this](const QString& d) { glInfo_->setText(d); });
    connect(pv, &PreviewWidget::statusMessage, this, [this](const QString& t) { statusBar()->showMessage(t, 5000); });
    connect(inspector_, &Inspector::statusMessage, this, [this](const QString& t) { statusBar()->showMessage(t, 8000); });
    connect(canvasPanel_->canvas(), &UvCanvas::statusMessage, this,
            [this](const QString& t) { statusBar()->showMessage(t, 5000); });
    connect(export_, &ExportDialog::saveRequested, this, [this] { save(); });
    connect(export_, &ExportDialog::bakeFinished, this, [this](bool ok, bool cancelled) {
        statusBar()->showMessage(!ok ? tr("Export failed: %1").arg(export_->lastError())
                                 : cancelled ? tr("Export cancelled")
                                             : tr("Exported %n file(s)", nullptr, static_cast<int>(export_->writtenFiles().size())),
                                 8000);
    });
    connect(session_->undoStack(), &QUndoStack::cleanChanged, this, [this] { updateTitle(); });
    connect(session_, &DocumentSession::filePathChanged, this, [this] { updateTitle(); });
    connect(session_, &DocumentSession::documentChanged, this, [this] { updateTitle(); });
    // Undo and redo (of Import Mesh, say) bring back the mesh the document names; checked
    // once the current operation is over, so Open doesn't load the mesh twice.
    connect(session_->undoStack(), &QUndoStack::indexChanged, this,
            [this] { QTimer::singleShot(0, this, [this] { syncMeshWithDocument(); }); });

    autosaveTimer_ = new QTimer(this);
    connect(autosaveTimer_, &QTimer::timeout, this, [this] { writeAutosave(); });
    if (options_.autosave) autosaveTimer_->start(std::max(1, options_.autosaveSeconds) * 1000);

    {
        QSettings s = settings();
        pv->setNavigationStyle(s.value(QStringLiteral("navigation"), QStringLiteral("blender")).toString() ==
                                       QStringLiteral("maya")
                                   ? NavigationStyle::Maya
                                   : NavigationStyle::Blender);
    }

    // Panels of the other parts of the Studio (node editor, timeline, curve editor) are
    // added here, before the layout is restored.
    addAnimationPanels(*this);

    resize(1600, 1000);
    resizeDocks({findChild<QDockWidget*>(QStringLiteral("uvCanvasDock")), findChild<QDockWidget*>(QStringLiteral("inspectorDock"))},
                {540, 380}, Qt::Horizontal);
    defaultState_ = saveState();
    restoreLayout();
    newDocument();
    updateTitle();
}

MainWindow::~MainWindow() {
    // The session is a child destroyed after this body; its undo stack still signals then.
    disconnect(session_->undoStack(), nullptr, this, nullptr);
    disconnect(session_, nullptr, this, nullptr);
    if (!autosavePath().isEmpty()) QFile::remove(autosavePath());
}

QDockWidget* MainWindow::makeDock(QWidget* panel, const QString& title, const QString& objectName,
                                  Qt::DockWidgetArea area) {
    auto* dock = new QDockWidget(title, this);
    dock->setObjectName(objectName);
    dock->setWidget(panel);
    dock->setAllowedAreas(Qt::AllDockWidgetAreas);
    addDockWidget(area, dock);
    viewMenu_->addAction(dock->toggleViewAction());
    return dock;
}

void MainWindow::addPanel(QWidget* panel, const QString& title, const QString& objectName, Qt::DockWidgetArea area) {
    QDockWidget* dock = makeDock(panel, title, objectName, area);
    if (layoutRestored_) restoreDockWidget(dock);
}

PreviewWidget* MainWindow::preview() const { return previewPanel_->preview(); }
UvCanvas* MainWindow::uvCanvas() const { return canvasPanel_->canvas(); }

void MainWindow::restoreLayout() {
    if (!options_.persistLayout) return;
    QSettings s = settings();
    restoreGeometry(s.value(QStringLiteral("window/geometry")).toByteArray());
    layoutRestored_ = restoreState(s.value(QStringLiteral("window/state")).toByteArray());
    layoutRestored_ = true;
}

// ---------------------------------------------------------------------------------------
// Menus

void MainWindow::buildMenus() {
    fileMenu_ = menuBar()->addMenu(tr("&File"));
    fileMenu_->addAction(tr("&New"), QKeySequence::New, this, [this] {
        if (maybeSave()) newDocument();
    });
    fileMenu_->addAction(tr("&Open…"), QKeySequence::Open, this, [this] {
        if (!maybeSave()) return;
        const QString path = QFileDialog::getOpenFileName(this, tr("Open preset"), QString(),
                                                          tr("Glint presets (*.json);;All files (*)"));
        if (!path.isEmpty()) openPreset(path);
    });
    recentMenu_ = fileMenu_->addMenu(tr("Open &Recent"));
    connect(recentMenu_, &QMenu::aboutToShow, this, [this] { refreshRecentMenu(); });
    fileMenu_->addAction(tr("Open &Sample"), this, [this] {
        if (maybeSave()) loadSample();
    });
    fileMenu_->addSeparator();
    fileMenu_->addAction(tr("&Save"), QKeySequence::Save, this, [this] { save(); });
    fileMenu_->addAction(tr("Save &As…"), QKeySequence(QStringLiteral("Ctrl+Shift+S")), this, [this] { saveAs(); });
    fileMenu_->addSeparator();
    fileMenu_->addAction(tr("&Import Mesh…"), QKeySequence(QStringLiteral("Ctrl+I")), this, [this] {
        QStringList patterns;
        for (const std::string& e : supportedMeshExtensions()) patterns << QStringLiteral("*") + QString::fromStdString(e);
        const QString path = QFileDialog::getOpenFileName(this, tr("Import mesh"), QString(),
                                                          tr("Meshes (%1);;All files (*)").arg(patterns.join(QLatin1Char(' '))));
        if (!path.isEmpty()) importMesh(path);
    });
    fileMenu_->addAction(tr("Open &Character…"), this, [this] {
        QStringList patterns;
        for (const std::string& e : supportedMeshExtensions()) patterns << QStringLiteral("*") + QString::fromStdString(e);
        const QString path = QFileDialog::getOpenFileName(this, tr("Open character"), QString(),
                                                          tr("Characters (*.glb *.gltf *.vrm *.fbx *.pmx *.dae);;Meshes (%1);;All files (*)")
                                                              .arg(patterns.join(QLatin1Char(' '))));
        if (!path.isEmpty()) openCharacter(path);
    });
    fileMenu_->addAction(tr("&Export…"), QKeySequence(QStringLiteral("Ctrl+E")), this, [this] { showExportDialog(); });
    fileMenu_->addAction(tr("Export to E&ngine…"), this, [this] { showEngineExportDialog(); });
    fileMenu_->addSeparator();
    fileMenu_->addAction(tr("&Quit"), QKeySequence::Quit, this, &QWidget::close);

    QMenu* edit = menuBar()->addMenu(tr("&Edit"));
    QAction* undo = session_->undoStack()->createUndoAction(this, tr("&Undo"));
    undo->setShortcuts({QKeySequence(QStringLiteral("Ctrl+Z"))});
    QAction* redo = session_->undoStack()->createRedoAction(this, tr("&Redo"));
    redo->setShortcuts({QKeySequence(QStringLiteral("Ctrl+Shift+Z")), QKeySequence(QStringLiteral("Ctrl+Y"))});
    edit->addAction(undo);
    edit->addAction(redo);
    edit->addAction(tr("&History"), QKeySequence(QStringLiteral("Ctrl+H")), this, [this] {
        historyDock_->show();
        historyDock_->raise();
    });
    edit->addSeparator();
    QAction* del = edit->addAction(tr("&Delete Points"), this, [this] { uvCanvas()->deleteSelection(); });
    del->setShortcut(QKeySequence::Delete);
    QAction* all = edit->addAction(tr("Select &All Points"), this, [this] { uvCanvas()->selectAll(); });
    all->setShortcut(QKeySequence::SelectAll);   // a text field keeps Ctrl+A for its own text
    edit->addSeparator();
    QAction* fit = edit->addAction(tr("&Fit Layer to Poses"), QKeySequence(QStringLiteral("Ctrl+Shift+F")), this,
                                   [this] { fitCurrentLayer(); });
    fit->setObjectName(QStringLiteral("fitLayerAction"));
    edit->addSeparator();
    edit->addAction(tr("&Preferences…"), QKeySequence(QStringLiteral("Ctrl+,")), this, [this] { showPreferences(); });

    viewMenu_ = menuBar()->addMenu(tr("&View"));
    QAction* frame = viewMenu_->addAction(tr("&Frame"), this, [this] {
        preview()->frameMesh();
        uvCanvas()->frameAll();
    });
    frame->setShortcut(QKeySequence(Qt::Key_F));
    frame->setShortcutContext(Qt::WindowShortcut);
    viewMenu_->addAction(tr("Fro&nt View"), this, [this] { preview()->viewFront(); });
    viewMenu_->addAction(tr("&Side View"), this, [this] { preview()->viewSide(); });
    viewMenu_->addAction(tr("&Top View"), this, [this] { preview()->viewTop(); });
    viewMenu_->addAction(tr("Scene &Camera"), this, [this] { preview()->viewFromSceneCamera(); });
    viewMenu_->addAction(tr("&Key View into Shot"), QKeySequence(QStringLiteral("Ctrl+Alt+0")), this,
                         [this] { preview()->keyViewIntoShot(); });
    // What the preview's tool bar holds, here too (the bar wraps; a menu is found by name).
    viewMenu_->addSeparator();
    QAction* follows = viewMenu_->addAction(tr("Highlight &Follows View"));
    follows->setObjectName(QStringLiteral("followsViewAction"));
    follows->setCheckable(true);
    follows->setChecked(true);
    follows->setToolTip(tr("On: the preview's camera drives du, dv. Off: the document's scene camera does, as in the bake."));
    connect(follows, &QAction::toggled, this, [this](bool on) { preview()->setFollowsView(on); });
    QAction* pose = viewMenu_->addAction(tr("&Pose Tool"));
    pose->setObjectName(QStringLiteral("poseToolAction"));
    pose->setCheckable(true);
    pose->setToolTip(tr("Drag a highlight on the hair to pose it (P in the preview)"));
    connect(pose, &QAction::toggled, this, [this](bool on) { preview()->setTool(on ? PreviewTool::Pose : PreviewTool::Navigate); });
    QMenu* lookup = viewMenu_->addMenu(tr("Highlight &Lookup"));
    for (const auto& [name, mode] : {std::pair{tr("Cube map"), render::HighlightLookup::CubeMap},
                                     std::pair{tr("Direct"), render::HighlightLookup::Direct}})
        lookup->addAction(name, this, [this, mode] {
            preview()->settings().lookup = mode;
            preview()->update();
        });
    QAction* sphere = viewMenu_->addAction(tr("Guide &Sphere"));
    sphere->setCheckable(true);
    sphere->setChecked(true);
    connect(sphere, &QAction::toggled, this, [this](bool on) {
        preview()->settings().guideSphere = on;
        preview()->update();
    });
    viewMenu_->addSeparator();
    viewMenu_->addAction(tr("&Reset Layout"), this, [this] { restoreState(defaultState_); });
    viewMenu_->addSeparator();

    QMenu* help = menuBar()->addMenu(tr("&Help"));
    help->addAction(tr("&User Guide"), QKeySequence::HelpContents, this, [this] { showUserGuide(); });
    help->addAction(tr("&About Glint Studio"), this, [this] { QMessageBox::about(this, tr("About Glint Studio"), aboutText()); });
}

QString MainWindow::aboutText() const {
    return tr("<b>Glint Studio %1</b><br>Stylized anime hair highlights (\"angel ring\") after "
              "<i>Parametric Stylized Highlight for Character Animation Based on 3D Scene Data</i> "
              "(SIGGRAPH 2014).<br>OpenGL: %2")
        .arg(QStringLiteral(GLINT_VERSION), preview()->contextDescription().toHtmlEscaped());
}

bool MainWindow::fitCurrentLayer() {
    bool ok = false;
    const QString text = glint::ui::fitCurrentLayer(*session_, false, false, &ok);
    statusBar()->showMessage(text, 10000);
    return ok;
}

void MainWindow::showPreferences() {
    QDialog dlg(this);
    dlg.setWindowTitle(tr("Preferences"));
    auto* form = new QFormLayout(&dlg);
    auto* nav = new QComboBox(&dlg);
    nav->addItem(tr("Blender (middle/left drag orbits, Shift pans, wheel zooms)"), QStringLiteral("blender"));
    nav->addItem(tr("Maya (Alt+left orbits, Alt+middle pans, Alt+right zooms)"), QStringLiteral("maya"));
    nav->setCurrentIndex(preview()->navigationStyle() == NavigationStyle::Maya ? 1 : 0);
    form->addRow(tr("3D navigation"), nav);
    auto* autosave = new QSpinBox(&dlg);
    autosave->setRange(5, 3600);
    autosave->setSuffix(tr(" s"));
    autosave->setValue(options_.autosaveSeconds);
    form->addRow(tr("Autosave every"), autosave);
    auto* cube = new QComboBox(&dlg);
    for (int n : {128, 256, 512, 1024}) cube->addItem(QString::number(n), n);
    cube->setCurrentIndex(std::max(0, cube->findData(preview()->settings().cubeSize)));
    form->addRow(tr("Preview cube size"), cube);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dlg);
    form->addRow(buttons);
    connect(buttons, &QDialogButtonBox::accepted, &dlg, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, &dlg, &QDialog::reject);
    if (dlg.exec() != QDialog::Accepted) return;
    const bool maya = nav->currentData().toString() == QStringLiteral("maya");
    preview()->setNavigationStyle(maya ? NavigationStyle::Maya : NavigationStyle::Blender);
    options_.autosaveSeconds = autosave->value();
    if (options_.autosave) autosaveTimer_->start(options_.autosaveSeconds * 1000);
    preview()->settings().cubeSize = cube->currentData().toInt();
    preview()->update();
    QSettings s = settings();
    s.setValue(QStringLiteral("navigation"), maya ? QStringLiteral("maya") : QStringLiteral("blender"));
}

// ---------------------------------------------------------------------------------------
// Files

void MainWindow::showError(const QString& title, const QString& text) {
    lastError_ = text;
    auto* box = new QMessageBox(QMessageBox::Warning, title, text, QMessageBox::Ok, this);
    box->setObjectName(QStringLiteral("errorDialog"));
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->open();   // window-modal, does not block the caller
    statusBar()->showMessage(title, 8000);
    emit errorShown(text);
}

void MainWindow::updateTitle() {
    const QString path = session_->filePath();
    QString name = QString::fromStdString(session_->document().name);
    if (name.isEmpty()) name = tr("untitled");
    setWindowModified(session_->isModified());
    setWindowTitle(QStringLiteral("%1%2[*] — %3Glint Studio")
                       .arg(name, sample_ ? tr(" (sample)") : QString(),
                            path.isEmpty() ? QString() : QDir::toNativeSeparators(path) + QStringLiteral(" — ")));
}

void MainWindow::newDocument() {
    Document d = starterDocument();
    if (!session_->meshPath().isEmpty()) d.mesh = fs::absolute(session_->meshPath().toStdString()).string();
    sample_ = false;
    session_->reset(std::move(d), QString());
    session_->setCurrentNode(QStringLiteral("highlight"));
}

bool MainWindow::openFile(const QString& path) {
    if (isMeshFile(path)) return importMesh(path);
    return openPreset(path);
}

bool MainWindow::openPreset(const QString& path) {
    const QString name = QFileInfo(path).fileName();
    Document doc;
    std::shared_ptr<const Character> mesh;
    QString meshPath;
    try {
        doc = loadPreset(path.toStdString());
    } catch (const std::exception& e) {
        showError(tr("Can't open %1").arg(name), tr("%1 was not opened:\n\n%2").arg(path, formatProblems(e)));
        return false;
    }

    QString meshProblem;
    if (doc.mesh) {
        const fs::path mp = resolveMeshPath(doc, path.toStdString());
        try {
            mesh = std::make_shared<const Character>(loadCharacter(mp));
            meshPath = QString::fromStdString(mp.string());
        } catch (const std::exception& e) {
            // The preset is fine; the mesh it names isn't there: open it on the mesh on show.
            meshProblem = tr("%1 names the mesh %2 (\"mesh\"), which can't be read; the preview keeps the mesh it "
                             "shows (File ▸ Import Mesh to pick another):\n\n%3")
                              .arg(path, QString::fromStdString(mp.string()), formatProblems(e));
        }
    }
    sample_ = false;
    const bool namesMesh = doc.mesh.has_value();
    session_->reset(std::move(doc), QFileInfo(path).absoluteFilePath());
    // A preset without a mesh keeps the mesh on show.
    if (namesMesh && mesh) showMesh(std::move(mesh), meshPath);
    if (!meshProblem.isEmpty()) showError(tr("Mesh not found"), meshProblem);
    const auto layers = highlightLayers(session_->document());
    session_->setCurrentNode(layers.empty() ? QString() : QString::fromStdString(layers.front()));
    addRecent(QFileInfo(path).absoluteFilePath());
    statusBar()->showMessage(tr("Opened %1").arg(path), 5000);
    return true;
}

bool MainWindow::loadSample() {
    const QString preset = QDir(options_.resourceDir).filePath(QStringLiteral("angel_ring.json"));
    if (!QFileInfo::exists(preset)) {
        showError(tr("No sample"), tr("The bundled sample %1 is missing.").arg(preset));
        return false;
    }
    if (!openPreset(preset)) return false;
    // An untitled copy, so that Save never writes over the bundled file.
    Document d = session_->document();
    if (d.mesh) d.mesh = fs::absolute(resolveMeshPath(d, preset.toStdString())).string();
    session_->reset(std::move(d), QString());
    const auto layers = highlightLayers(session_->document());
    session_->setCurrentNode(layers.empty() ? QString() : QString::fromStdString(layers.front()));
    sample_ = true;
    updateTitle();
    return true;
}

void MainWindow::syncMeshWithDocument() {
    const Document& d = session_->document();
    if (!d.mesh) return;   // a document that names no mesh keeps the one on show
    fs::path p = *d.mesh;
    if (p.is_relative()) {
        if (session_->filePath().isEmpty()) return;
        p = fs::absolute(session_->filePath().toStdString()).parent_path() / p;
    }
    const QString wanted = QFileInfo(QString::fromStdString(p.string())).absoluteFilePath();
    if (wanted == QFileInfo(session_->meshPath()).absoluteFilePath() || !QFileInfo::exists(wanted)) return;
    try {
        showMesh(std::make_shared<const Character>(loadCharacter(wanted.toStdString())), wanted);
    } catch (const std::exception& e) {
        statusBar()->showMessage(tr("The document's mesh %1 could not be loaded: %2").arg(wanted, QString::fromUtf8(e.what())), 8000);
    }
}

// A file that moves (skinned, animated, or a VRM with its humanoid) is shown as a
// character, posed at every frame (docs/characters.md); others as a plain mesh.
void MainWindow::showMesh(std::shared_ptr<const Character> c, const QString& path) {
    const bool moves = c->isSkinned() || animationSpan(*c).animated || c->vrm.has_value() || !c->skin.morphs.empty();
    if (moves) session_->setCharacter(std::move(c), path);
    else session_->setMesh(c->mesh, path);
}

bool MainWindow::openCharacter(const QString& path) {
    std::shared_ptr<const Character> c;
    try {
        c = std::make_shared<const Character>(loadCharacter(path.toStdString()));
    } catch (const std::exception& e) {
        showError(tr("Can't open %1").arg(QFileInfo(path).fileName()),
                  tr("%1 was not opened as a character:\n\n%2").arg(path, formatProblems(e)));
        return false;
    }
    const QString absolute = QFileInfo(path).absoluteFilePath();
    const AnimationSpan span = animationSpan(*c);
    session_->setCharacter(c, absolute);
    // The document names the file, and a document without a frame range of its own gets
    // the character's keyed frames, so the timeline plays its animation.
    try {
        session_->edit(tr("Open character"), [&](Document& d) {
            d.mesh = meshPathFor(absolute, session_->filePath());
            if (span.animated && !d.explicitFrameRange() && !d.isAnimated()) {
                const ShotClock clock = characterClock(*c, d, std::nullopt);
                const int first = d.frameRange().start;
                const int last = std::max(first, static_cast<int>(std::ceil(clock.frameAt(span.end) - 1e-6)));
                d.setFrameRange(FrameRange{first, last});
            }
        });
    } catch (const InputError& e) {
        statusBar()->showMessage(QString::fromStdString(e.diagnostics().front().format()), 8000);
    }
    std::string said;
    if (const CharacterRig* rig = session_->rig())
        for (const std::string& line : rig->choices()) said += (said.empty() ? "" : "; ") + line;
    statusBar()->showMessage(tr("Opened the character %1%2").arg(QFileInfo(path).fileName(),
                                                                  said.empty() ? QString() : QStringLiteral(": ") + QString::fromStdString(said)),
                             10000);
    return true;
}

bool MainWindow::importMesh(const QString& path, std::optional<QString> subMesh) {
    MeshData mesh;
    try {
        mesh = loadMesh(path.toStdString());
    } catch (const std::exception& e) {
        showError(tr("Can't import %1").arg(QFileInfo(path).fileName()),
                  tr("%1 was not imported:\n\n%2").arg(path, formatProblems(e)));
        return false;
    }
    std::optional<std::size_t> pick;
    if (mesh.subMeshes.size() > 1) {
        QString chosen;
        if (subMesh) {
            chosen = *subMesh;
        } else {
            QStringList items{tr("(all sub-meshes)")};
            int guess = 0;
            for (std::size_t i = 0; i < mesh.subMeshes.size(); ++i) {
                const QString n = QString::fromStdString(mesh.subMeshes[i].name);
                items << QStringLiteral("%1  (%2 triangles)").arg(n).arg(mesh.subMeshes[i].triangleCount);
                if (guess == 0 && n.contains(QStringLiteral("hair"), Qt::CaseInsensitive)) guess = static_cast<int>(i) + 1;
            }
            bool ok = false;
            const QString item = QInputDialog::getItem(this, tr("Hair sub-mesh"),
                                                       tr("The highlight goes on which part of %1?").arg(QFileInfo(path).fileName()),
                                                       items, guess, false, &ok);
            if (!ok) return false;
            const auto index = items.indexOf(item);
            if (index > 0) chosen = QString::fromStdString(mesh.subMeshes[static_cast<std::size_t>(index - 1)].name);
        }
        if (!chosen.isEmpty()) {
            pick = findSubMesh(mesh, chosen.toStdString());
            if (!pick) {
                showError(tr("No sub-mesh %1").arg(chosen), tr("%1 has no sub-mesh called '%2'.").arg(path, chosen));
                return false;
            }
        }
    }
    const Aabb box = pick ? boundingBox(mesh, *pick) : boundingBox(mesh);
    const QString absolute = QFileInfo(path).absoluteFilePath();
    session_->setMesh(std::move(mesh), absolute);
    session_->setHighlightSubMesh(pick);
    // The preset names the mesh; with a hair sub-mesh picked, the guide sphere's centre is
    // written out so that `glint bake` of the saved preset uses the same O.
    try {
        session_->edit(tr("Import mesh"), [&](Document& d) {
            d.mesh = meshPathFor(absolute, session_->filePath());
            if (pick && !box.empty())
                if (const auto sphere = outputSphere(d); sphere && !d.param(*sphere, "center"))
                    d.setParam(*sphere, "center", box.centre());
        });
    } catch (const InputError& e) {
        statusBar()->showMessage(formatProblems(e), 8000);
    }
    preview()->frameMesh();
    statusBar()->showMessage(tr("Imported %1").arg(path), 5000);
    return true;
}

bool MainWindow::save() {
    if (session_->filePath().isEmpty() || sample_) return saveAs();
    return saveTo(session_->filePath());
}

bool MainWindow::saveAs() {
    QString start = session_->filePath();
    if (start.isEmpty()) start = QDir::current().filePath(QString::fromStdString(session_->document().name) + QStringLiteral(".json"));
    QString path = QFileDialog::getSaveFileName(this, tr("Save preset"), start, tr("Glint presets (*.json)"));
    if (path.isEmpty()) return false;
    if (QFileInfo(path).suffix().isEmpty()) path += QStringLiteral(".json");
    return saveTo(path);
}

bool MainWindow::saveTo(const QString& path) {
    const QString absolute = QFileInfo(path).absoluteFilePath();
    // The mesh path names the same file from the new folder, in the document and in every
    // state of its history (a file's place is no edit: no undo step).
    if (session_->document().mesh) session_->rebaseMeshPaths(session_->filePath(), absolute);
    try {
        savePreset(session_->document(), absolute.toStdString());
    } catch (const std::exception& e) {
        showError(tr("Can't save %1").arg(QFileInfo(path).fileName()),
                  tr("The preset was not saved (any earlier file there is unchanged):\n\n%1").arg(formatProblems(e)));
        return false;
    }
    sample_ = false;
    session_->setFilePath(absolute);
    session_->markSaved();
    addRecent(absolute);
    if (!autosavePath().isEmpty()) QFile::remove(autosavePath());
    updateTitle();
    statusBar()->showMessage(tr("Saved %1").arg(absolute), 5000);
    return true;
}

bool MainWindow::maybeSave() {
    if (!session_->isModified()) return true;
    const auto answer = QMessageBox::warning(this, tr("Unsaved changes"),
                                             tr("Save the changes to %1?").arg(QString::fromStdString(session_->document().name)),
                                             QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
    if (answer == QMessageBox::Cancel) return false;
    if (answer == QMessageBox::Save) return save();
    return true;
}

QStringList MainWindow::recentFiles() const { return settings().value(QStringLiteral("recentFiles")).toStringList(); }

void MainWindow::addRecent(const QString& path) {
    QStringList list = recentFiles();
    list.removeAll(path);
    list.prepend(path);
    while (list.size() > kMaxRecent) list.removeLast();
    QSettings s = settings();
    s.setValue(QStringLiteral("recentFiles"), list);
}

void MainWindow::refreshRecentMenu() {
    recentMenu_->clear();
    const QStringList list = recentFiles();
    for (const QString& f : list) {
        QAction* a = recentMenu_->addAction(QDir::toNativeSeparators(f), this, [this, f] {
            if (maybeSave()) openPreset(f);
        });
        a->setEnabled(QFileInfo::exists(f));
    }
    if (list.isEmpty()) recentMenu_->addAction(tr("(none)"))->setEnabled(false);
    recentMenu_->addSeparator();
    recentMenu_->addAction(tr("Clear"), this, [] {
        QSettings s = settings();
        s.remove(QStringLiteral("recentFiles"));
    });
}

// ---------------------------------------------------------------------------------------
// Autosave and recovery

QString MainWindow::autosavePath() const {
    QString dir = options_.recoveryDir;
    if (dir.isEmpty()) dir = QStandardPaths::writableLocation(QStandardPaths::AppLocalDataLocation) + QStringLiteral("/recovery");
    return QDir(dir).filePath(QStringLiteral("autosave-%1.json").arg(QCoreApplication::applicationPid()));
}

bool MainWindow::writeAutosave() {
    if (!session_->isModified()) return false;
    const QString path = autosavePath();
    QDir().mkpath(QFileInfo(path).absolutePath());
    Document d = session_->document();
    if (!session_->meshPath().isEmpty() && d.mesh) d.mesh = fs::absolute(session_->meshPath().toStdString()).string();
    try {
        savePreset(d, path.toStdString());
    } catch (const std::exception& e) {
        statusBar()->showMessage(tr("Autosave failed: %1").arg(QString::fromUtf8(e.what())), 8000);
        return false;
    }
    QJsonObject info{{QStringLiteral("file"), session_->filePath()}, {QStringLiteral("mesh"), session_->meshPath()}};
    QFile f(path + QStringLiteral(".info"));
    if (f.open(QIODevice::WriteOnly | QIODevice::Truncate)) f.write(QJsonDocument(info).toJson());
    return true;
}

QStringList MainWindow::findRecoveryFiles() const {
    QStringList out;
    const QDir dir = QFileInfo(autosavePath()).absoluteDir();
    for (const QFileInfo& fi : dir.entryInfoList({QStringLiteral("autosave-*.json")}, QDir::Files, QDir::Time)) {
        bool ok = false;
        const qint64 pid = fi.completeBaseName().mid(9).toLongLong(&ok);
        if (!ok || pid == QCoreApplication::applicationPid()) continue;
        if (::kill(static_cast<pid_t>(pid), 0) == 0) continue;   // that Studio still runs
        out << fi.absoluteFilePath();
    }
    return out;
}

bool MainWindow::offerRecovery() {
    const QStringList files = findRecoveryFiles();
    if (files.isEmpty()) return false;
    const QString file = files.front();
    const auto answer = QMessageBox::question(
        this, tr("Recover unsaved changes?"),
        tr("Glint Studio did not quit normally last time. Recover the unsaved changes autosaved at %1?\n\n(%2)")
            .arg(QFileInfo(file).lastModified().toString(Qt::TextDate), file),
        QMessageBox::Yes | QMessageBox::No | QMessageBox::Discard, QMessageBox::Yes);
    if (answer == QMessageBox::Discard) {
        for (const QString& f : files) {
            QFile::remove(f);
            QFile::remove(f + QStringLiteral(".info"));
        }
        return false;
    }
    if (answer != QMessageBox::Yes) return false;
    return recoverFrom(file);
}

bool MainWindow::recoverFrom(const QString& file) {
    Document recovered;
    try {
        recovered = loadPreset(file.toStdString());
    } catch (const std::exception& e) {
        showError(tr("Can't recover"), tr("The recovery file can't be read:\n\n%1").arg(formatProblems(e)));
        return false;
    }
    QString original, meshFile;
    QFile f(file + QStringLiteral(".info"));
    if (f.open(QIODevice::ReadOnly)) {
        const QJsonObject info = QJsonDocument::fromJson(f.readAll()).object();
        original = info.value(QStringLiteral("file")).toString();
        meshFile = info.value(QStringLiteral("mesh")).toString();
    }
    // The saved file (if any) first, then the recovered state as one undoable step, so the
    // document shows as modified and Undo goes back to what was saved.
    if (!original.isEmpty() && QFileInfo::exists(original) && openPreset(original)) {
        // opened
    } else {
        newDocument();
        original.clear();
    }
    if (!meshFile.isEmpty() && meshFile != session_->meshPath()) {
        try {
            session_->setMesh(loadMesh(meshFile.toStdString()), meshFile);
        } catch (const std::exception&) {
        }
    }
    if (!original.isEmpty() && recovered.mesh && !session_->meshPath().isEmpty())
        recovered.mesh = meshPathFor(session_->meshPath(), original);
    session_->edit(tr("Recovered changes"), [&](Document& d) { d = recovered; });
    QFile::remove(file);
    QFile::remove(file + QStringLiteral(".info"));
    const auto layers = highlightLayers(session_->document());
    session_->setCurrentNode(layers.empty() ? QString() : QString::fromStdString(layers.front()));
    statusBar()->showMessage(tr("Recovered the autosaved changes"), 8000);
    return true;
}

// ---------------------------------------------------------------------------------------

void MainWindow::showEngineExportDialog() {
    engineExport_->show();
    engineExport_->raise();
    engineExport_->activateWindow();
}

void MainWindow::showExportDialog() {
    export_->show();
    export_->raise();
    export_->activateWindow();
}

QWidget* MainWindow::showUserGuide() {
    auto* guide = findChild<QDialog*>(QStringLiteral("userGuide"));
    if (guide == nullptr) {
        guide = new QDialog(this, Qt::Window);
        guide->setObjectName(QStringLiteral("userGuide"));
        guide->setWindowTitle(tr("Glint Studio — User Guide"));
        auto* layout = new QVBoxLayout(guide);
        layout->setContentsMargins(0, 0, 0, 0);
        auto* browser = new GuideBrowser(guide);
        browser->setObjectName(QStringLiteral("userGuideBrowser"));
        browser->setOpenExternalLinks(true);
        layout->addWidget(browser);
        const QString file = QDir(options_.docDir).filePath(QStringLiteral("studio.md"));
        if (QFileInfo::exists(file)) {
            browser->setSearchPaths({options_.docDir});
            browser->setSource(QUrl::fromLocalFile(file), QTextDocument::MarkdownResource);
            browser->fitImages();
        } else {
            browser->setPlainText(tr("The user guide studio.md was not found in %1.").arg(options_.docDir));
        }
        guide->resize(900, 760);
    }
    guide->show();
    guide->raise();
    return guide;
}

bool MainWindow::saveScreenshot(const QString& path) {
    show();
    QElapsedTimer t;
    t.start();
    bool rendered = false;
    const auto c = connect(preview(), &PreviewWidget::frameRendered, this, [&rendered] { rendered = true; });
    preview()->update();
    while (t.elapsed() < 20000 && (!rendered || t.elapsed() < 500)) QApplication::processEvents(QEventLoop::AllEvents, 20);
    disconnect(c);
    for (int i = 0; i < 5; ++i) QApplication::processEvents();
    const QPixmap shot = grab();
    return shot.save(path, "PNG");
}

void MainWindow::closeEvent(QCloseEvent* event) {
    if (!maybeSave()) {
        event->ignore();
        return;
    }
    if (options_.persistLayout) {
        QSettings s = settings();
        s.setValue(QStringLiteral("window/geometry"), saveGeometry());
        s.setValue(QStringLiteral("window/state"), saveState());
    }
    QFile::remove(autosavePath());
    QFile::remove(autosavePath() + QStringLiteral(".info"));
    event->accept();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
    if (event->mimeData()->hasUrls()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
    if (openDropped(event->mimeData()->urls())) event->acceptProposedAction();
}

bool MainWindow::openDropped(const QList<QUrl>& urls) {
    bool any = false;
    for (const QUrl& url : urls) {
        if (!url.isLocalFile()) continue;
        const QString path = url.toLocalFile();
        if (isMeshFile(path)) any = importMesh(path) || any;
        else if (maybeSave()) any = openPreset(path) || any;
    }
    return any;
}

}  // namespace glint::ui
