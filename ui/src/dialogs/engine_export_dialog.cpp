// File ▸ Export to Engine (glint/ui/dialogs/engine_export_dialog.hpp).
#include "glint/ui/dialogs/engine_export_dialog.hpp"

#include <cmath>
#include <filesystem>
#include <vector>

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QRegularExpression>
#include <QSpinBox>
#include <QVBoxLayout>

#include "glint/bake/frame_range.hpp"
#include <QUndoStack>

#include "glint/error.hpp"
#include "glint/export/engine_export.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/preset.hpp"
#include "glint/ui/document/document_session.hpp"

namespace glint::ui {

namespace {

QString shellQuote(const QString& s) {
    if (!s.isEmpty() && s.indexOf(QRegularExpression(QStringLiteral("[^A-Za-z0-9_./,:=+-]"))) < 0) return s;
    QString out = s;
    out.replace(QLatin1Char('\''), QStringLiteral("'\\''"));
    return QLatin1Char('\'') + out + QLatin1Char('\'');
}

struct TargetItem {
    const char* name;
    const char* label;
};
constexpr TargetItem kTargets[] = {{"godot", "Godot 3 (spatial shader, material, script)"},
                                   {"blender", "Blender (material node group, drivers)"},
                                   {"three", "three.js (ES module, ShaderMaterial)"},
                                   {"hlsl", "HLSL include (Unity, Unreal; untested there)"},
                                   {"glsl", "GLSL include"}};

}  // namespace

EngineExportDialog::EngineExportDialog(DocumentSession* session, QWidget* parent) : QDialog(parent), session_(session) {
    setObjectName(QStringLiteral("engineExportDialog"));
    setWindowTitle(tr("Export to Engine"));
    auto* top = new QVBoxLayout(this);
    auto* form = new QFormLayout;
    top->addLayout(form);

    target_ = new QComboBox(this);
    target_->setObjectName(QStringLiteral("target"));
    for (const TargetItem& t : kTargets) target_->addItem(tr(t.label), QString::fromLatin1(t.name));
    form->addRow(tr("Target"), target_);
    mode_ = new QComboBox(this);
    mode_->setObjectName(QStringLiteral("mode"));
    mode_->addItem(tr("direct: the engine shifts the masks from its camera and light"), QStringLiteral("direct"));
    mode_->addItem(tr("baked: Glint's cube maps per frame, a lookup-only shader"), QStringLiteral("baked"));
    form->addRow(tr("Mode"), mode_);

    frames_ = new QLineEdit(this);
    frames_->setObjectName(QStringLiteral("frames"));
    frames_->setPlaceholderText(tr("1-48, 1-240x2, 1,5,10-20 (empty: the current frame)"));
    auto* framesRow = new QHBoxLayout;
    framesRow->addWidget(frames_, 1);
    auto* shot = new QPushButton(tr("Shot"), this);
    framesRow->addWidget(shot);
    connect(shot, &QPushButton::clicked, this, [this] {
        const FrameRange r = session_->document().frameRange();
        frames_->setText(r.start == r.end ? QString::number(r.start) : QStringLiteral("%1-%2").arg(r.start).arg(r.end));
    });
    form->addRow(tr("Frames"), framesRow);

    maskSize_ = new QSpinBox(this);
    maskSize_->setObjectName(QStringLiteral("maskSize"));
    maskSize_->setRange(8, 4096);
    maskSize_->setValue(256);
    maskSize_->setSuffix(tr(" px (width twice that)"));
    form->addRow(tr("Mask height"), maskSize_);
    cubeSize_ = new QSpinBox(this);
    cubeSize_->setObjectName(QStringLiteral("cubeSize"));
    cubeSize_->setRange(8, 4096);
    cubeSize_->setValue(256);
    cubeSize_->setSuffix(tr(" px faces"));
    form->addRow(tr("Cube size (baked)"), cubeSize_);

    folder_ = new QLineEdit(this);
    folder_->setObjectName(QStringLiteral("folder"));
    folder_->setPlaceholderText(tr("the package folder (new or empty)"));
    auto* folderRow = new QHBoxLayout;
    folderRow->addWidget(folder_, 1);
    auto* browse = new QPushButton(tr("Browse…"), this);
    folderRow->addWidget(browse);
    connect(browse, &QPushButton::clicked, this, [this] {
        const QString d = QFileDialog::getExistingDirectory(this, tr("Package folder"), folder_->text());
        if (!d.isEmpty()) folder_->setText(d);
    });
    form->addRow(tr("Folder"), folderRow);
    replace_ = new QCheckBox(tr("Replace the folder if it is not empty"), this);
    replace_->setObjectName(QStringLiteral("replace"));
    form->addRow(QString(), replace_);

    notice_ = new QLabel(this);
    notice_->setObjectName(QStringLiteral("notice"));
    notice_->setWordWrap(true);
    top->addWidget(notice_);
    command_ = new QLabel(this);
    command_->setObjectName(QStringLiteral("command"));
    command_->setWordWrap(true);
    command_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    top->addWidget(command_);
    status_ = new QLabel(this);
    status_->setObjectName(QStringLiteral("status"));
    status_->setWordWrap(true);
    top->addWidget(status_);

    auto* buttons = new QDialogButtonBox(this);
    QPushButton* exportButton = buttons->addButton(tr("Export"), QDialogButtonBox::AcceptRole);
    exportButton->setObjectName(QStringLiteral("exportButton"));
    buttons->addButton(QDialogButtonBox::Close);
    top->addWidget(buttons);
    connect(exportButton, &QPushButton::clicked, this, [this] { exportPackage(); });
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);

    for (QComboBox* c : {target_, mode_}) connect(c, &QComboBox::currentIndexChanged, this, [this] { refresh(); });
    for (QLineEdit* e : {frames_, folder_}) connect(e, &QLineEdit::textChanged, this, [this] { refresh(); });
    for (QSpinBox* s : {maskSize_, cubeSize_}) connect(s, &QSpinBox::valueChanged, this, [this] { refresh(); });
    connect(replace_, &QCheckBox::toggled, this, [this] { refresh(); });
    connect(session_, &DocumentSession::documentChanged, this, [this] { refresh(); });
    // Save and Save As change the file and the saved state, not the document: the notice
    // and the command follow them too.
    connect(session_, &DocumentSession::filePathChanged, this, [this] { refresh(); });
    connect(session_->undoStack(), &QUndoStack::cleanChanged, this, [this] { refresh(); });
    refresh();
}

void EngineExportDialog::setTarget(const QString& target) {
    const int i = target_->findData(target);
    if (i >= 0) target_->setCurrentIndex(i);
}
void EngineExportDialog::setMode(const QString& mode) {
    const int i = mode_->findData(mode);
    if (i >= 0) mode_->setCurrentIndex(i);
}
void EngineExportDialog::setFrames(const QString& frames) { frames_->setText(frames); }
void EngineExportDialog::setFolder(const QString& folder) { folder_->setText(folder); }
void EngineExportDialog::setReplace(bool on) { replace_->setChecked(on); }

QString EngineExportDialog::commandLine() const {
    const QString preset = session_->filePath().isEmpty() ? tr("PRESET.json") : shellQuote(session_->filePath());
    const QString frames = frames_->text().trimmed().isEmpty()
                               ? QString::number(static_cast<int>(std::lround(session_->currentFrame())))
                               : frames_->text().trimmed();
    QString c = QStringLiteral("glint export %1 --target %2 --out %3 --frames %4")
                    .arg(preset, target_->currentData().toString(),
                         folder_->text().trimmed().isEmpty() ? tr("FOLDER") : shellQuote(folder_->text().trimmed()),
                         shellQuote(frames));
    const bool baked = mode_->currentData().toString() == QStringLiteral("baked");
    if (baked) c += QStringLiteral(" --mode baked");
    if (maskSize_->value() != 256) c += QStringLiteral(" --mask-size %1").arg(maskSize_->value());
    if (baked && cubeSize_->value() != 256) c += QStringLiteral(" --cube-size %1").arg(cubeSize_->value());
    if (replace_->isChecked()) c += QStringLiteral(" --force");
    // A mesh outside the preset's folder is read with --asset-path (docs/security.md).
    if (!session_->filePath().isEmpty())
        if (const std::filesystem::path meshFolder = meshFolderToAllow(session_->document(), session_->filePath().toStdString());
            !meshFolder.empty())
            c += QStringLiteral(" --asset-path ") + shellQuote(QString::fromStdString(meshFolder.string()));
    return c;
}

QString EngineExportDialog::notice() const {
    if (session_->savedFileIsAsShown()) return tr("The command exports the saved file: the same package, byte for byte.");
    if (session_->filePath().isEmpty())
        return tr("The document is not saved: Export writes it as shown; save it to export it from the command line.");
    return tr("The saved file is not what the Studio shows (unsaved changes, or the guide sphere's centre comes from "
              "another mesh): Export writes the document as shown, the command the saved file.");
}

void EngineExportDialog::refresh() {
    cubeSize_->setEnabled(mode_->currentData().toString() == QStringLiteral("baked"));
    notice_->setText(notice());
    command_->setText(commandLine());
}

bool EngineExportDialog::exportPackage() {
    lastError_.clear();
    written_.clear();
    try {
        const QString folder = folder_->text().trimmed();
        if (folder.isEmpty()) throw InputError(Diagnostic{"", "Folder", "choose the package folder"});
        // In the dialog's words (the exporter's say --force).
        std::error_code ec;
        if (!replace_->isChecked() && std::filesystem::is_directory(folder.toStdString(), ec) &&
            !std::filesystem::is_empty(folder.toStdString(), ec))
            throw InputError(Diagnostic{"", "", tr("the folder %1 is not empty: tick “Replace the folder if it is not "
                                                   "empty” to export into it, or choose another")
                                                    .arg(folder)
                                                    .toStdString()});
        EngineExportOptions options;
        const std::optional<ExportTarget> target = parseExportTarget(target_->currentData().toString().toStdString());
        options.target = target.value_or(ExportTarget::Glsl);
        options.mode = mode_->currentData().toString() == QStringLiteral("baked") ? ExportMode::Baked : ExportMode::Direct;
        options.maskHeight = maskSize_->value();
        options.cubeSize = cubeSize_->value();
        options.force = replace_->isChecked();
        const Document& doc = session_->document();
        const QString file = session_->filePath();
        // The mesh the example scenes show: the one the file names (as glint export takes
        // it), else the mesh on show.
        if (doc.mesh && !file.isEmpty()) options.mesh = resolveMeshPath(doc, file.toStdString());
        else if (!session_->meshPath().isEmpty()) options.mesh = session_->meshPath().toStdString();
        options.presetName = !doc.name.empty() ? doc.name
                             : file.isEmpty()  ? std::string("untitled")
                                               : std::filesystem::path(file.toStdString()).stem().string();
        const std::vector<int> frames =
            frames_->text().trimmed().isEmpty()
                ? std::vector<int>{static_cast<int>(std::lround(session_->currentFrame()))}
                : parseFrameRange(frames_->text().trimmed().toStdString(), "Frames");
        EvalContext base = session_->evalContext();
        base.file = file.toStdString();
        options.head = exportHead(base);
        QApplication::setOverrideCursor(Qt::WaitCursor);
        struct Restore {
            ~Restore() { QApplication::restoreOverrideCursor(); }
        } restore;
        const std::vector<std::filesystem::path> files =
            exportEnginePackage(exportFrames(doc, base, frames), options, folder.toStdString());
        for (const std::filesystem::path& p : files)
            written_ << QDir(folder).filePath(QString::fromStdString(p.generic_string()));
    } catch (const std::exception& e) {
        lastError_ = QString::fromStdString(e.what());
    }
    const bool ok = lastError_.isEmpty();
    status_->setText(ok ? tr("Wrote %n file(s) into %1", nullptr, static_cast<int>(written_.size())).arg(folder_->text().trimmed())
                        : tr("Not exported: %1").arg(lastError_));
    emit exported(ok);
    return ok;
}

}  // namespace glint::ui
