#pragma once
// Glint Studio's main window: dockable panels (3D preview, UV canvas, inspector, history,
// and the panels other parts of the Studio add through addPanel), menus and shortcuts,
// the status bar, files (new, open, recent, save, save as, import mesh, drag and drop),
// autosave with crash recovery, and the export dialog. docs/studio.md is the user guide.

#include <memory>
#include <optional>

#include <QMainWindow>
#include <QString>
#include <QStringList>

class QDockWidget;
class QLabel;
class QMenu;
class QTimer;
class QUndoView;
class QUrl;

namespace glint {
struct Character;
}

namespace glint::ui {

class CharacterPanel;
class DocumentSession;
class ExportDialog;
class EngineExportDialog;
class Inspector;
class PreviewWidget;
class PreviewPanel;
class UvCanvas;
class UvCanvasPanel;

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    struct Options {
        // Folder with the bundled presets and the sample mesh (build/resources).
        QString resourceDir;
        // Restore the saved window layout and write it back on close.
        bool persistLayout = true;
        // Write a recovery file every autosaveSeconds while there are unsaved changes.
        bool autosave = true;
        int autosaveSeconds = 30;
        // Folder for the recovery files; empty: the user's application data folder.
        QString recoveryDir;
        // Folder of the user guide (studio.md and the docs it links); Help ▸ User Guide.
        QString docDir;
    };

    explicit MainWindow(Options options, QWidget* parent = nullptr);
    MainWindow() : MainWindow(Options{}) {}
    ~MainWindow() override;

    DocumentSession* session() { return session_; }

    // Adds a dockable panel, lists it in the View menu and includes it in the saved layout.
    void addPanel(QWidget* panel, const QString& title, const QString& objectName, Qt::DockWidgetArea area);

    // --- files (each shows an error dialog and returns false on failure; the open
    // document is then untouched) ---------------------------------------------------------
    void newDocument();
    bool openFile(const QString& path);     // a preset, or a mesh (imported)
    bool openPreset(const QString& path);
    // Imports a mesh; with several sub-meshes, `subMesh` picks the hair (absent: ask;
    // empty string: all of them).
    bool importMesh(const QString& path, std::optional<QString> subMesh = std::nullopt);
    // File ▸ Open Character…: a skinned, animated GLB/VRM/FBX/PMX on show, named by the
    // document, its keyed frames on the timeline (docs/characters.md).
    bool openCharacter(const QString& path);
    bool loadSample();                       // the bundled hair with its angel-ring preset
    // What a drop of files does: meshes are imported, presets opened. False if none was.
    bool openDropped(const QList<QUrl>& urls);
    bool save();
    bool saveAs();
    bool saveTo(const QString& path);
    // Asks to save unsaved changes; false when the user cancels.
    bool maybeSave();
    QStringList recentFiles() const;

    // --- recovery -----------------------------------------------------------------------
    QString autosavePath() const;
    bool writeAutosave();
    // Recovery files left by Studio processes that are gone.
    QStringList findRecoveryFiles() const;
    // Offers to recover (asks the user); returns true if a document was recovered.
    bool offerRecovery();
    bool recoverFrom(const QString& recoveryFile);

    void showExportDialog();
    // Help ▸ User Guide: docs/studio.md rendered in a window (non-modal); the window.
    QWidget* showUserGuide();
    ExportDialog* exportDialog() const { return export_; }
    void showEngineExportDialog();
    EngineExportDialog* engineExportDialog() const { return engineExport_; }

    // The window as a PNG once everything is drawn (for --screenshot).
    bool saveScreenshot(const QString& path);

    PreviewWidget* preview() const;
    PreviewPanel* previewPanel() const { return previewPanel_; }
    UvCanvasPanel* canvasPanel() const { return canvasPanel_; }
    UvCanvas* uvCanvas() const;
    // Help ▸ About's text (with the version).
    QString aboutText() const;
    // Edit ▸ Fit Layer to Poses (the preview's Fit): fits the current layer through its
    // poses (glint/ui/document/pose_edits.hpp); false, saying why, when refused.
    bool fitCurrentLayer();
    Inspector* inspector() const { return inspector_; }
    QMenu* viewMenu() const { return viewMenu_; }
    // The text of the last error dialog (for tests and logs).
    QString lastError() const { return lastError_; }

signals:
    void errorShown(const QString& text);

protected:
    void closeEvent(QCloseEvent* event) override;
    void dragEnterEvent(QDragEnterEvent* event) override;
    void dropEvent(QDropEvent* event) override;

private:
    void buildMenus();
    // Loads the mesh the document names when it differs from the one on show.
    void syncMeshWithDocument();
    void showMesh(std::shared_ptr<const Character> character, const QString& path);
    CharacterPanel* characterPanel_ = nullptr;
    void showError(const QString& title, const QString& text);
    void addRecent(const QString& path);
    void refreshRecentMenu();
    void updateTitle();
    void showPreferences();
    void restoreLayout();
    QDockWidget* makeDock(QWidget* panel, const QString& title, const QString& objectName, Qt::DockWidgetArea area);

    Options options_;
    DocumentSession* session_;
    PreviewPanel* previewPanel_ = nullptr;
    UvCanvasPanel* canvasPanel_ = nullptr;
    Inspector* inspector_ = nullptr;
    QUndoView* history_ = nullptr;
    QDockWidget* historyDock_ = nullptr;
    ExportDialog* export_ = nullptr;
    EngineExportDialog* engineExport_ = nullptr;
    QMenu* fileMenu_ = nullptr;
    QMenu* recentMenu_ = nullptr;
    QMenu* viewMenu_ = nullptr;
    QLabel* frameTime_ = nullptr;
    double lastFrameMs_ = 0.0;   // shown by frameTime_, twice a second
    QLabel* glInfo_ = nullptr;
    QTimer* autosaveTimer_ = nullptr;
    QString lastError_;
    QByteArray defaultState_;
    bool layoutRestored_ = false;
    bool sample_ = false;   // the document is the bundled sample (Save goes to Save As)
};

// The message of an InputError for a dialog: one line per problem, file and place first.
QString formatProblems(const std::exception& e);

}  // namespace glint::ui
