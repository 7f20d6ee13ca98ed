#pragma once
// File ▸ Export: bakes the open document's cube maps — one frame or a sequence — with
// every option of `glint bake` (frames, size, layout, format, depth, colour encoding,
// output folder and pattern, lat-long and preview images, camera and light overrides,
// a glTF shot's scene, guide sphere, mask height, threads, resume), or writes the
// document as a preset.
//
// The bake runs on a background thread (glint::runBakeJob, the code path of the CLI, so
// the files are byte-identical to `glint bake` with the same settings) with a progress
// bar and Cancel; the rest of the Studio stays usable. The dialog also shows the
// equivalent command line, and that command always reproduces the bake byte for byte:
// when the saved file is not what Studio shows (unsaved changes, an untitled document or
// the bundled sample, a guide-sphere centre that comes from the mesh on show rather than
// from the file), Bake first writes the document as it is to a snapshot preset in the
// output folder (FOLDER/NAME.snapshot.json, centres written out), bakes that file read
// back, and the command names it; "Save First" saves instead. A notice says which, and
// warns when the preview's view camera drives the highlight differently from the shot
// camera the bake uses, and when changed values are not keyed.
//
// The settings are kept per document: in the Studio's settings under the preset's path
// (restored when that preset is opened again), and for the open document while it is
// untitled.

#include <atomic>
#include <memory>
#include <optional>
#include <thread>

#include <QDialog>
#include <QString>
#include <QStringList>

#include "glint/graph/bake_job.hpp"
#include "glint/graph/document.hpp"

class QCheckBox;
class QComboBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;

namespace glint::ui {

class DocumentSession;

class ExportDialog : public QDialog {
    Q_OBJECT
public:
    explicit ExportDialog(DocumentSession* session, QWidget* parent = nullptr);
    ~ExportDialog() override;

    // The settings in the widgets as a job (the pattern joined to the folder). Throws
    // InputError naming the field for text that doesn't parse (frames, vectors).
    BakeJob job() const;
    // Fills the widgets (frames as written by formatFrameRange).
    void setJob(const BakeJob& job, const QString& folder, const QString& pattern);
    void setFolder(const QString& folder);
    void setPattern(const QString& pattern);
    void setFrames(const QString& frames);

    // Starts the bake; false (and the error shown) when the settings or the document are
    // bad — nothing is written then.
    bool start();
    void cancel();
    bool isRunning() const { return running_; }
    // Blocks until a running bake ends (for tests and the screenshot mode).
    void wait();
    QString lastError() const { return lastError_; }
    QStringList writtenFiles() const { return written_; }
    // The `glint bake` command with the same settings.
    QString commandLine() const;
    // True when Bake reads the saved file (named by the command); false when it writes
    // and bakes the snapshot bakePresetPath().
    bool bakesSavedFile() const;
    QString bakePresetPath() const;
    // The notice above the command (plain text): unsaved changes, camera, pending values.
    QString notice() const;
    // Writes the widgets' settings under the open document's preset path (File ▸ Export
    // settings are per document); loadSettings fills them back (false: none stored).
    void storeSettings() const;
    bool loadSettings();

    // Writes the document as a preset (atomic); false and an error shown on failure.
    bool exportPreset(const QString& path);

signals:
    // "Save First": the main window saves the document (Save As for an untitled one).
    void saveRequested();
    void progressed(int finished, int count);
    void bakeFinished(bool ok, bool cancelled);

protected:
    void closeEvent(QCloseEvent* event) override;
    void showEvent(QShowEvent* event) override;

private:
    void refreshDefaults();
    void refreshNotice();
    QString noticeHtml() const;
    QString baseName() const;
    // The open document as the snapshot at `path` holds it (mesh path relative to it, the
    // guide spheres' default centres written out).
    Document snapshotDocument(const QString& path) const;
    QString settingsKey() const;
    static QString defaultFolder();
    void finish(bool ok, bool cancelled, const QString& error, const QStringList& files);
    void setRunning(bool on);

    DocumentSession* session_;
    QLineEdit* frames_;
    QSpinBox* size_;
    QComboBox* layout_;
    QComboBox* format_;
    QComboBox* depth_;
    QComboBox* color_;
    QComboBox* pngCompression_;
    QLineEdit* folder_;
    QLineEdit* pattern_;
    QLineEdit* latlong_;
    QLineEdit* preview_;
    QLineEdit* camera_;
    QLineEdit* light_;
    QComboBox* lightKind_;
    QComboBox* node_;
    QLineEdit* scene_;
    QLineEdit* sceneCamera_;
    QLineEdit* sceneLight_;
    QLineEdit* sceneNode_;
    QSpinBox* maskHeight_;
    QSpinBox* threads_;
    QCheckBox* resume_;
    QProgressBar* progress_;
    QLabel* status_;
    QLabel* command_;
    QLabel* notice_;
    QPushButton* saveFirst_;
    QString settingsFor_;   // the settings key the widgets hold
    QPushButton* exportButton_;
    QPushButton* cancelButton_;
    bool patternEdited_ = false;
    bool running_ = false;
    std::atomic<bool> cancel_{false};
    std::thread worker_;
    QString lastError_;
    QStringList written_;
};

}  // namespace glint::ui
