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
// equivalent command line.

#include <atomic>
#include <memory>
#include <optional>
#include <thread>

#include <QDialog>
#include <QString>
#include <QStringList>

#include "glint/graph/bake_job.hpp"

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

    // Writes the document as a preset (atomic); false and an error shown on failure.
    bool exportPreset(const QString& path);

signals:
    void progressed(int finished, int count);
    void bakeFinished(bool ok, bool cancelled);

protected:
    void closeEvent(QCloseEvent* event) override;

private:
    void refreshDefaults();
    void finish(bool ok, bool cancelled, const QString& error, const QStringList& files);
    void setRunning(bool on);

    DocumentSession* session_;
    QLineEdit* frames_;
    QSpinBox* size_;
    QComboBox* layout_;
    QComboBox* format_;
    QComboBox* depth_;
    QComboBox* color_;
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
