#pragma once
// File ▸ Export to Engine: writes the open document as a package for an engine or a DCC
// (glint export, docs/engines.md): target (Godot, Blender, three.js, HLSL, GLSL), mode
// (direct or baked), frames, mask and cube sizes, output folder. The package comes from
// the code path of the command line (exportFrames + exportEnginePackage), so it is the
// same bytes as `glint export` with the same settings on the saved file; the dialog shows
// that command, and a notice when the saved file is not what the Studio shows (unsaved
// changes, untitled, a guide-sphere centre from another mesh) — then the command exports
// the saved file and this export the document as shown.

#include <QDialog>
#include <QString>
#include <QStringList>

class QCheckBox;
class QComboBox;
class QLabel;
class QLineEdit;
class QSpinBox;

namespace glint::ui {

class DocumentSession;

class EngineExportDialog : public QDialog {
    Q_OBJECT
public:
    explicit EngineExportDialog(DocumentSession* session, QWidget* parent = nullptr);

    // Setters for the widgets (tests, and the settings a user typed).
    void setTarget(const QString& target);   // godot, blender, three, hlsl, glsl
    void setMode(const QString& mode);       // direct, baked
    void setFrames(const QString& frames);
    void setFolder(const QString& folder);
    void setReplace(bool on);

    // Writes the package; false, nothing written and the error shown when the settings or
    // the document cannot be exported.
    bool exportPackage();
    QString lastError() const { return lastError_; }
    QStringList writtenFiles() const { return written_; }
    // The `glint export` command with the same settings.
    QString commandLine() const;
    QString notice() const;

signals:
    void exported(bool ok);

private:
    void refresh();

    DocumentSession* session_;
    QComboBox* target_;
    QComboBox* mode_;
    QLineEdit* frames_;
    QSpinBox* maskSize_;
    QSpinBox* cubeSize_;
    QLineEdit* folder_;
    QCheckBox* replace_;
    QLabel* notice_;
    QLabel* command_;
    QLabel* status_;
    QString lastError_;
    QStringList written_;
};

}  // namespace glint::ui
