// The export dialog (glint/ui/dialogs/export_dialog.hpp).
#include "glint/ui/dialogs/export_dialog.hpp"

#include <cmath>
#include <filesystem>

#include <QCheckBox>
#include <QCloseEvent>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QRegularExpression>
#include <QCoreApplication>
#include <QPushButton>
#include <QSettings>
#include <QUndoStack>
#include <QSpinBox>
#include <QVBoxLayout>

#include "glint/bake/frame_range.hpp"
#include "glint/error.hpp"
#include "glint/graph/preset.hpp"
#include "glint/ui/document/document_helpers.hpp"
#include "glint/ui/document/document_session.hpp"

namespace glint::ui {

namespace {

std::optional<glm::dvec3> parseVec(const QString& text, const std::string& option) {
    const QString t = text.trimmed();
    if (t.isEmpty()) return std::nullopt;
    const QStringList parts = t.split(QLatin1Char(','));
    glm::dvec3 v(0.0);
    bool good = parts.size() == 3;
    for (int i = 0; good && i < 3; ++i) {
        bool ok = false;
        v[i] = parts[i].trimmed().toDouble(&ok);
        good = ok && std::isfinite(v[i]);
    }
    if (!good) throw InputError(Diagnostic{"", option, "expected three finite numbers X,Y,Z, got '" + t.toStdString() + "'"});
    return v;
}

QString q(std::string_view s) { return QString::fromUtf8(s.data(), static_cast<qsizetype>(s.size())); }

QString shellQuote(const QString& s) {
    if (!s.isEmpty() && s.indexOf(QRegularExpression(QStringLiteral("[^A-Za-z0-9_./,:=+-]"))) < 0) return s;
    QString out = s;
    out.replace(QLatin1Char('\''), QStringLiteral("'\\''"));
    return QLatin1Char('\'') + out + QLatin1Char('\'');
}

}  // namespace

ExportDialog::ExportDialog(DocumentSession* session, QWidget* parent) : QDialog(parent), session_(session) {
    setObjectName(QStringLiteral("exportDialog"));
    setWindowTitle(tr("Export"));
    auto* top = new QVBoxLayout(this);

    auto* what = new QGroupBox(tr("Cube maps"), this);
    auto* form = new QFormLayout(what);
    frames_ = new QLineEdit(what);
    frames_->setObjectName(QStringLiteral("frames"));
    frames_->setPlaceholderText(tr("1-48, 1-240x2, 1,5,10-20 (empty: the current frame)"));
    auto* framesRow = new QHBoxLayout;
    framesRow->addWidget(frames_, 1);
    auto* current = new QPushButton(tr("Current"), what);
    auto* shot = new QPushButton(tr("Shot"), what);
    framesRow->addWidget(current);
    framesRow->addWidget(shot);
    connect(current, &QPushButton::clicked, this, [this] {
        frames_->setText(QString::number(static_cast<int>(std::lround(session_->currentFrame()))));
    });
    connect(shot, &QPushButton::clicked, this, [this] {
        const FrameRange r = session_->document().frameRange();
        frames_->setText(r.start == r.end ? QString::number(r.start) : QStringLiteral("%1-%2").arg(r.start).arg(r.end));
    });
    form->addRow(tr("Frames"), framesRow);
    size_ = new QSpinBox(what);
    size_->setObjectName(QStringLiteral("size"));
    size_->setRange(1, 8192);
    size_->setValue(256);
    size_->setSuffix(tr(" px faces"));
    form->addRow(tr("Size N"), size_);
    layout_ = new QComboBox(what);
    layout_->setObjectName(QStringLiteral("layout"));
    for (const CubeLayout l : kCubeLayouts) layout_->addItem(q(layoutName(l)), static_cast<int>(l));
    form->addRow(tr("Layout"), layout_);
    format_ = new QComboBox(what);
    format_->setObjectName(QStringLiteral("format"));
    format_->addItem(tr("from the pattern's extension"), QString());
    for (const char* f : {"png", "exr", "tif"}) format_->addItem(QString::fromLatin1(f), QString::fromLatin1(f));
    form->addRow(tr("Format"), format_);
    depth_ = new QComboBox(what);
    depth_->setObjectName(QStringLiteral("depth"));
    depth_->addItem(tr("default (8 for PNG/TIFF, half for EXR)"), QString());
    for (const char* d : {"8", "16", "half", "float"}) depth_->addItem(QString::fromLatin1(d), QString::fromLatin1(d));
    form->addRow(tr("Depth"), depth_);
    color_ = new QComboBox(what);
    color_->setObjectName(QStringLiteral("color"));
    color_->addItem(tr("default (sRGB for PNG/TIFF, linear for EXR)"), QString());
    color_->addItem(QStringLiteral("srgb"), QStringLiteral("srgb"));
    color_->addItem(QStringLiteral("linear"), QStringLiteral("linear"));
    form->addRow(tr("Colour"), color_);
    pngCompression_ = new QComboBox(what);
    pngCompression_->setObjectName(QStringLiteral("pngCompression"));
    pngCompression_->addItem(tr("default (zlib level 6)"), QString());
    pngCompression_->addItem(tr("fast (larger files)"), QStringLiteral("fast"));
    pngCompression_->addItem(tr("small (slower)"), QStringLiteral("small"));
    pngCompression_->setToolTip(tr("How hard PNG files are compressed; the pixels are the same"));
    form->addRow(tr("PNG compression"), pngCompression_);
    folder_ = new QLineEdit(what);
    folder_->setObjectName(QStringLiteral("folder"));
    auto* folderRow = new QHBoxLayout;
    folderRow->addWidget(folder_, 1);
    auto* browse = new QPushButton(tr("Browse…"), what);
    folderRow->addWidget(browse);
    connect(browse, &QPushButton::clicked, this, [this] {
        const QString d = QFileDialog::getExistingDirectory(this, tr("Output folder"), folder_->text());
        if (!d.isEmpty()) folder_->setText(d);
    });
    form->addRow(tr("Folder"), folderRow);
    pattern_ = new QLineEdit(what);
    pattern_->setObjectName(QStringLiteral("pattern"));
    pattern_->setToolTip(tr("#### is the zero-padded frame number, {face} the face token (px nx py ny pz nz)"));
    connect(pattern_, &QLineEdit::textEdited, this, [this] { patternEdited_ = true; });
    form->addRow(tr("File pattern"), pattern_);
    latlong_ = new QLineEdit(what);
    latlong_->setObjectName(QStringLiteral("latlong"));
    latlong_->setPlaceholderText(tr("optional: also a 4N x 2N lat-long image, e.g. ring_latlong.####.exr"));
    form->addRow(tr("Lat-long"), latlong_);
    preview_ = new QLineEdit(what);
    preview_->setObjectName(QStringLiteral("previewPattern"));
    preview_->setPlaceholderText(tr("optional: an opaque picture for people, e.g. ring_preview.####.png"));
    form->addRow(tr("Preview"), preview_);
    camera_ = new QLineEdit(what);
    camera_->setObjectName(QStringLiteral("camera"));
    camera_->setPlaceholderText(tr("optional X,Y,Z: the eye for every frame (else the scene's)"));
    form->addRow(tr("Camera"), camera_);
    auto* lightRow = new QHBoxLayout;
    lightKind_ = new QComboBox(what);
    lightKind_->setObjectName(QStringLiteral("lightKind"));
    lightKind_->addItem(tr("point at"));
    lightKind_->addItem(tr("direction"));
    light_ = new QLineEdit(what);
    light_->setObjectName(QStringLiteral("light"));
    light_->setPlaceholderText(tr("optional X,Y,Z (else the scene's light)"));
    lightRow->addWidget(lightKind_);
    lightRow->addWidget(light_, 1);
    form->addRow(tr("Light"), lightRow);
    scene_ = new QLineEdit(what);
    scene_->setObjectName(QStringLiteral("scene"));
    scene_->setPlaceholderText(tr("optional glTF/GLB or FBX shot: its camera, light and head node drive the bake"));
    auto* sceneRow = new QHBoxLayout;
    sceneRow->addWidget(scene_, 1);
    auto* sceneBrowse = new QPushButton(tr("Browse…"), what);
    sceneRow->addWidget(sceneBrowse);
    connect(sceneBrowse, &QPushButton::clicked, this, [this] {
        const QString f = QFileDialog::getOpenFileName(this, tr("Shot"), scene_->text(), tr("Shots (*.glb *.gltf *.vrm *.fbx)"));
        if (!f.isEmpty()) scene_->setText(f);
    });
    form->addRow(tr("Scene"), sceneRow);
    auto* sceneNames = new QHBoxLayout;
    sceneCamera_ = new QLineEdit(what);
    sceneCamera_->setObjectName(QStringLiteral("sceneCamera"));
    sceneCamera_->setPlaceholderText(tr("camera (first)"));
    sceneLight_ = new QLineEdit(what);
    sceneLight_->setObjectName(QStringLiteral("sceneLight"));
    sceneLight_->setPlaceholderText(tr("light (first)"));
    sceneNode_ = new QLineEdit(what);
    sceneNode_->setObjectName(QStringLiteral("sceneNode"));
    sceneNode_->setPlaceholderText(tr("head node (none)"));
    sceneNames->addWidget(sceneCamera_);
    sceneNames->addWidget(sceneLight_);
    sceneNames->addWidget(sceneNode_);
    form->addRow(tr("Scene names"), sceneNames);
    node_ = new QComboBox(what);
    node_->setObjectName(QStringLiteral("node"));
    form->addRow(tr("Guide sphere"), node_);
    maskHeight_ = new QSpinBox(what);
    maskHeight_->setObjectName(QStringLiteral("maskHeight"));
    maskHeight_->setRange(0, 16384);
    maskHeight_->setSpecialValueText(tr("auto (2N)"));
    form->addRow(tr("Mask height"), maskHeight_);
    threads_ = new QSpinBox(what);
    threads_->setObjectName(QStringLiteral("threads"));
    threads_->setRange(0, 256);
    threads_->setSpecialValueText(tr("auto"));
    form->addRow(tr("Threads"), threads_);
    resume_ = new QCheckBox(tr("skip frames whose files all exist"), what);
    resume_->setObjectName(QStringLiteral("resume"));
    form->addRow(tr("Resume"), resume_);
    top->addWidget(what);

    auto* noticeRow = new QHBoxLayout;
    notice_ = new QLabel(this);
    notice_->setObjectName(QStringLiteral("exportNotice"));
    notice_->setWordWrap(true);
    notice_->setTextFormat(Qt::RichText);
    noticeRow->addWidget(notice_, 1);
    saveFirst_ = new QPushButton(tr("Save First"), this);
    saveFirst_->setObjectName(QStringLiteral("saveFirstButton"));
    saveFirst_->setToolTip(tr("Save the document, so that the bake and the command below use the saved file"));
    noticeRow->addWidget(saveFirst_, 0, Qt::AlignTop);
    top->addLayout(noticeRow);
    connect(saveFirst_, &QPushButton::clicked, this, [this] { emit saveRequested(); });

    command_ = new QLabel(this);
    command_->setObjectName(QStringLiteral("commandLine"));
    command_->setWordWrap(true);
    command_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    command_->setStyleSheet(QStringLiteral("font-family: monospace; color: #aab;"));
    top->addWidget(command_);
    progress_ = new QProgressBar(this);
    progress_->setObjectName(QStringLiteral("progress"));
    progress_->setRange(0, 1);
    progress_->setValue(0);
    top->addWidget(progress_);
    status_ = new QLabel(this);
    status_->setObjectName(QStringLiteral("status"));
    status_->setWordWrap(true);
    top->addWidget(status_);

    auto* buttons = new QDialogButtonBox(this);
    exportButton_ = buttons->addButton(tr("Bake"), QDialogButtonBox::AcceptRole);
    exportButton_->setObjectName(QStringLiteral("bakeButton"));
    auto* presetButton = buttons->addButton(tr("Export Preset…"), QDialogButtonBox::ActionRole);
    cancelButton_ = buttons->addButton(tr("Cancel Bake"), QDialogButtonBox::RejectRole);
    cancelButton_->setObjectName(QStringLiteral("cancelButton"));
    cancelButton_->setEnabled(false);
    auto* close = buttons->addButton(QDialogButtonBox::Close);
    top->addWidget(buttons);
    connect(exportButton_, &QPushButton::clicked, this, [this] { start(); });
    connect(cancelButton_, &QPushButton::clicked, this, &ExportDialog::cancel);
    connect(close, &QPushButton::clicked, this, [this] {
        storeSettings();
        hide();
    });
    connect(presetButton, &QPushButton::clicked, this, [this] {
        const QString path = QFileDialog::getSaveFileName(this, tr("Export preset"), folder_->text(), tr("Glint presets (*.json)"));
        if (!path.isEmpty()) exportPreset(path);
    });

    const auto updateCommand = [this] { command_->setText(commandLine()); };
    for (QLineEdit* e : {frames_, folder_, pattern_, latlong_, preview_, camera_, light_, scene_, sceneCamera_, sceneLight_, sceneNode_})
        connect(e, &QLineEdit::textChanged, this, updateCommand);
    for (QComboBox* c : {layout_, format_, depth_, color_, pngCompression_, lightKind_, node_})
        connect(c, &QComboBox::currentIndexChanged, this, updateCommand);
    for (QSpinBox* s : {size_, maskHeight_, threads_}) connect(s, &QSpinBox::valueChanged, this, updateCommand);
    connect(resume_, &QCheckBox::toggled, this, updateCommand);
    connect(folder_, &QLineEdit::textChanged, this, [this] { refreshNotice(); });
    connect(camera_, &QLineEdit::textChanged, this, [this] { refreshNotice(); });
    connect(layout_, &QComboBox::currentIndexChanged, this, [this] { refreshDefaults(); });
    connect(session_, &DocumentSession::documentChanged, this, [this] { refreshDefaults(); });
    connect(session_, &DocumentSession::filePathChanged, this, [this] {
        // Another document (or the same one saved under a new name): its settings, if stored.
        if (!settingsFor_.isEmpty()) storeSettings();
        settingsFor_ = settingsKey();
        // A document just opened (empty history) without stored settings starts from the
        // defaults; one saved under a new name keeps what the widgets hold.
        if (!loadSettings() && session_->undoStack()->count() == 0) {
            setJob(BakeJob{}, defaultFolder(), QString());
            patternEdited_ = false;
        }
        refreshDefaults();
    });
    connect(session_->undoStack(), &QUndoStack::cleanChanged, this, [this] {
        command_->setText(commandLine());
        refreshNotice();
    });
    for (auto signal : {&DocumentSession::viewEyeChanged, &DocumentSession::pendingChanged})
        connect(session_, signal, this, [this] { refreshNotice(); });
    connect(session_, &DocumentSession::currentFrameChanged, this, [this] { refreshNotice(); });
    connect(session_, &DocumentSession::meshChanged, this, [this] { refreshNotice(); });
    folder_->setText(defaultFolder());
    settingsFor_ = settingsKey();
    refreshDefaults();
}

ExportDialog::~ExportDialog() {
    cancel_.store(true);
    if (worker_.joinable()) worker_.join();
}

QString ExportDialog::baseName() const {
    QString base = QString::fromStdString(session_->document().name).trimmed();
    base.replace(QRegularExpression(QStringLiteral("[^A-Za-z0-9_-]+")), QStringLiteral("_"));
    return base.isEmpty() ? QStringLiteral("highlight") : base;
}

void ExportDialog::refreshDefaults() {
    const Document& doc = session_->document();
    if (!patternEdited_) {
        const QString base = baseName();
        const auto layout = static_cast<CubeLayout>(layout_->currentData().toInt());
        pattern_->setText(layout == CubeLayout::Faces       ? base + QStringLiteral("_{face}.####.png")
                          : layout == CubeLayout::ExrCube   ? base + QStringLiteral(".####.exr")
                                                            : base + QStringLiteral("_") + q(layoutName(layout)) +
                                                                  QStringLiteral(".####.png"));
    }
    const QString keep = node_->currentData().toString();
    node_->blockSignals(true);
    node_->clear();
    node_->addItem(tr("the output's"), QString());
    for (const Node& n : doc.nodes())
        if (n.type == node_types::kGuideSphere) node_->addItem(QString::fromStdString(n.id), QString::fromStdString(n.id));
    node_->setCurrentIndex(std::max(0, node_->findData(keep)));
    node_->blockSignals(false);
    command_->setText(commandLine());
    refreshNotice();
}

bool ExportDialog::bakesSavedFile() const { return session_->savedFileIsAsShown(); }

QString ExportDialog::bakePresetPath() const {
    if (bakesSavedFile()) return session_->filePath();
    const QDir folder(folder_->text().trimmed().isEmpty() ? QStringLiteral(".") : folder_->text().trimmed());
    return QFileInfo(folder.filePath(baseName() + QStringLiteral(".snapshot.json"))).absoluteFilePath();
}

Document ExportDialog::snapshotDocument(const QString& path) const {
    Document d = session_->document();
    const EvalContext ctx = session_->evalContext();
    if (ctx.defaultOrigin)
        for (const Node& n : session_->document().nodes())
            if (n.type == node_types::kGuideSphere && !n.params.contains("center")) d.setParam(n.id, "center", *ctx.defaultOrigin);
    if (d.mesh) {
        if (!session_->meshPath().isEmpty())
            d.mesh = meshPathFor(session_->meshPath().toStdString(), path.toStdString());
        else if (!session_->filePath().isEmpty())
            d.mesh = std::filesystem::absolute(resolveMeshPath(d, session_->filePath().toStdString())).string();
    }
    return d;
}

QString ExportDialog::notice() const { return noticeHtml().remove(QRegularExpression(QStringLiteral("<[^>]*>"))); }

// Only while the dialog is shown (it evaluates the document): edits elsewhere don't pay.
void ExportDialog::refreshNotice() {
    if (!isVisible()) return;
    notice_->setText(noticeHtml());
    saveFirst_->setVisible(!bakesSavedFile());
}

void ExportDialog::showEvent(QShowEvent* event) {
    QDialog::showEvent(event);
    command_->setText(commandLine());
    refreshNotice();
}

QString ExportDialog::noticeHtml() const {
    QStringList parts;
    const bool saved = bakesSavedFile();
    if (saved) {
        parts << tr("Bakes the saved file %1.").arg(session_->filePath().toHtmlEscaped());
    } else {
        const QString why = session_->filePath().isEmpty() ? tr("The document is not saved")
                            : session_->isModified()      ? tr("The document has unsaved changes")
                                                          : tr("The saved file doesn't say which guide-sphere centre the mesh on "
                                                               "show gives");
        parts << QStringLiteral("<span style='color:#ffb347'>⚠ %1.</span> %2")
                     .arg(why, tr("Bake uses what Studio shows: it first writes it to %1 and bakes that file, "
                                  "which the command below names. Or Save First.")
                                   .arg(bakePresetPath().toHtmlEscaped()));
    }
    if (camera_->text().trimmed().isEmpty()) {
        if (const auto diff = session_->viewShotDifference()) {
            parts << QStringLiteral("<span style='color:#ffb347'>⚠ %1</span>")
                         .arg(tr("The preview's view camera drives the highlight you see (Follows view), but the bake "
                                 "uses the shot camera: at frame %1 the layer '%2' is at du %3, dv %4 in the view and du "
                                 "%5, dv %6 in the shot. View ▸ Key View into Shot makes the shot see what you see; "
                                 "untick Follows view to watch the shot.")
                                  .arg(session_->currentFrame(), 0, 'g', 6)
                                  .arg(QString::fromStdString(diff->layer).toHtmlEscaped())
                                  .arg(diff->view.du, 0, 'f', 4)
                                  .arg(diff->view.dv, 0, 'f', 4)
                                  .arg(diff->shot.du, 0, 'f', 4)
                                  .arg(diff->shot.dv, 0, 'f', 4));
        }
    }
    if (const auto n = static_cast<int>(session_->pendingValues().size()); n > 0)
        parts << QStringLiteral("<span style='color:#ffb347'>⚠ %1</span>")
                     .arg(tr("%n changed value(s) are not keyed: the bake doesn't have them (key them with ◆).", nullptr, n));
    return parts.join(QStringLiteral("<br>"));
}

void ExportDialog::setFolder(const QString& folder) { folder_->setText(folder); }
void ExportDialog::setPattern(const QString& pattern) {
    pattern_->setText(pattern);
    patternEdited_ = true;
}
void ExportDialog::setFrames(const QString& frames) { frames_->setText(frames); }

void ExportDialog::setJob(const BakeJob& job, const QString& folder, const QString& pattern) {
    frames_->setText(QString::fromStdString(formatFrameRange(job.frames)));
    size_->setValue(job.size);
    layout_->setCurrentIndex(layout_->findData(static_cast<int>(job.layout)));
    format_->setCurrentIndex(job.format ? format_->findData(q(formatName(*job.format))) : 0);
    depth_->setCurrentIndex(job.depth ? depth_->findData(q(depthName(*job.depth))) : 0);
    color_->setCurrentIndex(job.color ? color_->findData(q(encodingName(*job.color))) : 0);
    pngCompression_->setCurrentIndex(
        job.pngCompression && *job.pngCompression != PngCompression::Default
            ? pngCompression_->findData(q(pngCompressionName(*job.pngCompression))) : 0);
    setFolder(folder);
    setPattern(pattern);
    latlong_->setText(QString::fromStdString(job.latlong));
    preview_->setText(QString::fromStdString(job.preview));
    const auto vec = [](const glm::dvec3& v) {
        return QStringLiteral("%1,%2,%3").arg(v.x, 0, 'g', 17).arg(v.y, 0, 'g', 17).arg(v.z, 0, 'g', 17);
    };
    camera_->setText(job.eye ? vec(*job.eye) : QString());
    if (job.lightPosition) {
        lightKind_->setCurrentIndex(0);
        light_->setText(vec(*job.lightPosition));
    } else if (job.lightDirection) {
        lightKind_->setCurrentIndex(1);
        light_->setText(vec(*job.lightDirection));
    } else {
        light_->clear();
    }
    node_->setCurrentIndex(std::max(0, node_->findData(QString::fromStdString(job.node))));
    scene_->setText(QString::fromStdString(job.scene));
    sceneCamera_->setText(QString::fromStdString(job.sceneCamera));
    sceneLight_->setText(QString::fromStdString(job.sceneLight));
    sceneNode_->setText(QString::fromStdString(job.sceneNode));
    maskHeight_->setValue(job.maskHeight);
    threads_->setValue(job.threads);
    resume_->setChecked(job.resume);
}

BakeJob ExportDialog::job() const {
    BakeJob j;
    const QString frames = frames_->text().trimmed();
    if (!frames.isEmpty()) j.frames = parseFrameRange(frames.toStdString(), "--frames");
    j.size = size_->value();
    j.layout = static_cast<CubeLayout>(layout_->currentData().toInt());
    if (const QString f = format_->currentData().toString(); !f.isEmpty()) j.format = formatFromName(f.toStdString());
    if (const QString d = depth_->currentData().toString(); !d.isEmpty()) j.depth = depthFromName(d.toStdString());
    if (const QString c = color_->currentData().toString(); !c.isEmpty()) j.color = encodingFromName(c.toStdString());
    if (const QString c = pngCompression_->currentData().toString(); !c.isEmpty())
        j.pngCompression = pngCompressionFromName(c.toStdString());
    const QDir folder(folder_->text().trimmed().isEmpty() ? QStringLiteral(".") : folder_->text().trimmed());
    const auto inFolder = [&](const QString& p) { return p.trimmed().isEmpty() ? std::string() : folder.filePath(p.trimmed()).toStdString(); };
    j.out = inFolder(pattern_->text());
    j.latlong = inFolder(latlong_->text());
    j.preview = inFolder(preview_->text());
    j.eye = parseVec(camera_->text(), "--camera");
    if (lightKind_->currentIndex() == 0) j.lightPosition = parseVec(light_->text(), "--light");
    else j.lightDirection = parseVec(light_->text(), "--light-dir");
    j.node = node_->currentData().toString().toStdString();
    j.scene = scene_->text().trimmed().toStdString();
    j.sceneCamera = sceneCamera_->text().trimmed().toStdString();
    j.sceneLight = sceneLight_->text().trimmed().toStdString();
    j.sceneNode = sceneNode_->text().trimmed().toStdString();
    j.maskHeight = maskHeight_->value();
    j.threads = threads_->value();
    j.resume = resume_->isChecked();
    return j;
}

QString ExportDialog::commandLine() const {
    const QString preset = bakePresetPath();
    QStringList a{QStringLiteral("glint"), QStringLiteral("bake"), shellQuote(preset)};
    const auto add = [&](const QString& opt, const QString& value) {
        if (!value.trimmed().isEmpty()) a << opt << shellQuote(value.trimmed());
    };
    const QDir folder(folder_->text().trimmed().isEmpty() ? QStringLiteral(".") : folder_->text().trimmed());
    add(QStringLiteral("--frames"), frames_->text());
    a << QStringLiteral("--size") << QString::number(size_->value());
    if (layout_->currentIndex() != 0) add(QStringLiteral("--layout"), layout_->currentText());
    add(QStringLiteral("--format"), format_->currentData().toString());
    add(QStringLiteral("--depth"), depth_->currentData().toString());
    add(QStringLiteral("--color"), color_->currentData().toString());
    add(QStringLiteral("--png-compression"), pngCompression_->currentData().toString());
    add(QStringLiteral("--out"), folder.filePath(pattern_->text().trimmed()));
    if (!latlong_->text().trimmed().isEmpty()) add(QStringLiteral("--latlong"), folder.filePath(latlong_->text().trimmed()));
    if (!preview_->text().trimmed().isEmpty()) add(QStringLiteral("--preview"), folder.filePath(preview_->text().trimmed()));
    add(QStringLiteral("--camera"), camera_->text());
    add(lightKind_->currentIndex() == 0 ? QStringLiteral("--light") : QStringLiteral("--light-dir"), light_->text());
    add(QStringLiteral("--scene"), scene_->text());
    add(QStringLiteral("--scene-camera"), sceneCamera_->text());
    add(QStringLiteral("--scene-light"), sceneLight_->text());
    add(QStringLiteral("--scene-node"), sceneNode_->text());
    add(QStringLiteral("--node"), node_->currentData().toString());
    if (maskHeight_->value() > 0) a << QStringLiteral("--mask-height") << QString::number(maskHeight_->value());
    if (threads_->value() > 0) a << QStringLiteral("--threads") << QString::number(threads_->value());
    if (resume_->isChecked()) a << QStringLiteral("--resume");
    // The command line reads a preset's mesh only inside the preset's folder or a folder
    // named with --asset-path (docs/security.md): name the mesh's when it lies elsewhere.
    const Document doc = bakesSavedFile() ? session_->document() : snapshotDocument(preset);
    if (const std::filesystem::path meshFolder = meshFolderToAllow(doc, preset.toStdString()); !meshFolder.empty())
        a << QStringLiteral("--asset-path") << shellQuote(QString::fromStdString(meshFolder.string()));
    return a.join(QLatin1Char(' '));
}

void ExportDialog::setRunning(bool on) {
    running_ = on;
    exportButton_->setEnabled(!on);
    cancelButton_->setEnabled(on);
}

bool ExportDialog::start() {
    if (running_) return false;
    if (worker_.joinable()) worker_.join();
    lastError_.clear();
    written_.clear();
    storeSettings();
    const bool fromSaved = bakesSavedFile();
    const QString presetPath = bakePresetPath();
    Document doc = fromSaved ? session_->document() : snapshotDocument(presetPath);
    EvalContext ctx = session_->evalContext();
    ctx.frame.reset();
    PreparedBakeJob prepared;
    try {
        const BakeJob settings = job();
        prepared = prepareBakeJob(doc, ctx, settings);   // everything checked before anything is written
        if (!fromSaved) {
            // The snapshot, read back: the bake is of exactly the file the command names,
            // with the context `glint bake` gives it (its centres are written out).
            savePreset(doc, presetPath.toStdString());
            doc = loadPreset(presetPath.toStdString());
            // glint bake binds the snapshot's character as the session does (presetContext):
            // its centres are written out, and a head stays the model frame.
            const std::shared_ptr<const ModelFrameSource> head = ctx.modelFrame;
            ctx = EvalContext{};
            ctx.file = presetPath.toStdString();
            ctx.modelFrame = head;
            prepared = prepareBakeJob(doc, ctx, settings);
        }
    } catch (const InputError& e) {
        QStringList lines;
        for (const Diagnostic& d : e.diagnostics()) lines << QString::fromStdString(d.format());
        lastError_ = lines.join(QLatin1Char('\n'));
        status_->setText(tr("Nothing was written:\n%1").arg(lastError_));
        emit bakeFinished(false, false);
        return false;
    } catch (const std::exception& e) {
        lastError_ = QString::fromUtf8(e.what());
        status_->setText(tr("Nothing was written:\n%1").arg(lastError_));
        emit bakeFinished(false, false);
        return false;
    }
    const int count = static_cast<int>(prepared.frames.size());
    progress_->setRange(0, count);
    progress_->setValue(0);
    status_->setText(tr("Baking %n frame(s)…", nullptr, count));
    cancel_.store(false);
    setRunning(true);
    worker_ = std::thread([this, doc, ctx, prepared, count] {
        bool ok = true, cancelled = false;
        QString error;
        QStringList files;
        try {
            const BakeJobResult r = runBakeJob(
                doc, ctx, prepared,
                [this, count](const BakeJobProgress& p) {
                    const int done = static_cast<int>(p.finished);
                    QMetaObject::invokeMethod(
                        this, [this, done, count] {
                            progress_->setValue(done);
                            emit progressed(done, count);
                        },
                        Qt::QueuedConnection);
                },
                &cancel_);
            cancelled = r.cancelled;
            for (const std::string& f : r.files) files << QString::fromStdString(f);
        } catch (const std::exception& e) {
            ok = false;
            error = QString::fromUtf8(e.what());
        }
        QMetaObject::invokeMethod(
            this, [this, ok, cancelled, error, files] { finish(ok, cancelled, error, files); }, Qt::QueuedConnection);
    });
    return true;
}

void ExportDialog::finish(bool ok, bool cancelled, const QString& error, const QStringList& files) {
    if (worker_.joinable()) worker_.join();
    setRunning(false);
    written_ = files;
    lastError_ = error;
    if (!ok) status_->setText(tr("The bake failed: %1\n(images finished before stay in place)").arg(error));
    else if (cancelled) status_->setText(tr("Cancelled: %n file(s) written; tick Resume to complete later.", nullptr, static_cast<int>(files.size())));
    else status_->setText(tr("Done: %n file(s) written.", nullptr, static_cast<int>(files.size())));
    emit bakeFinished(ok, cancelled);
}

void ExportDialog::cancel() { cancel_.store(true); }

void ExportDialog::wait() {
    while (running_) {
        QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    }
}

bool ExportDialog::exportPreset(const QString& path) {
    Document doc = session_->document();
    // Keep the mesh path pointing at the same file from the new folder.
    if (doc.mesh && !session_->meshPath().isEmpty()) doc.mesh = meshPathFor(session_->meshPath().toStdString(), path.toStdString());
    try {
        savePreset(doc, path.toStdString());
    } catch (const std::exception& e) {
        lastError_ = QString::fromUtf8(e.what());
        status_->setText(tr("The preset was not written: %1").arg(lastError_));
        return false;
    }
    status_->setText(tr("Preset written: %1").arg(path));
    return true;
}

QString ExportDialog::settingsKey() const { return session_->filePath(); }
QString ExportDialog::defaultFolder() { return QDir::current().filePath(QStringLiteral("out/export")); }

namespace {
QSettings studioSettings() { return QSettings(QStringLiteral("Glint"), QStringLiteral("Glint Studio")); }
constexpr auto kExportSettings = "export/byPreset";
}  // namespace

void ExportDialog::storeSettings() const {
    if (settingsFor_.isEmpty()) return;   // untitled: the widgets keep them while it is open
    QVariantMap v;
    for (const QLineEdit* e : {frames_, folder_, pattern_, latlong_, preview_, camera_, light_, scene_, sceneCamera_, sceneLight_, sceneNode_})
        v.insert(e->objectName(), e->text());
    for (const QComboBox* c : {layout_, format_, depth_, color_, pngCompression_, lightKind_}) v.insert(c->objectName(), c->currentIndex());
    v.insert(node_->objectName(), node_->currentData());
    for (const QSpinBox* b : {size_, maskHeight_, threads_}) v.insert(b->objectName(), b->value());
    v.insert(resume_->objectName(), resume_->isChecked());
    v.insert(QStringLiteral("patternEdited"), patternEdited_);
    QSettings s = studioSettings();
    QVariantMap all = s.value(QLatin1String(kExportSettings)).toMap();
    all.insert(settingsFor_, v);
    s.setValue(QLatin1String(kExportSettings), all);
}

bool ExportDialog::loadSettings() {
    if (settingsFor_.isEmpty()) return false;
    const QVariantMap all = studioSettings().value(QLatin1String(kExportSettings)).toMap();
    if (!all.contains(settingsFor_)) return false;
    const QVariantMap v = all.value(settingsFor_).toMap();
    for (QComboBox* c : {layout_, format_, depth_, color_, pngCompression_, lightKind_})
        if (v.contains(c->objectName())) c->setCurrentIndex(std::clamp(v.value(c->objectName()).toInt(), 0, std::max(0, c->count() - 1)));
    node_->setCurrentIndex(std::max(0, node_->findData(v.value(node_->objectName()).toString())));
    for (QLineEdit* e : {frames_, folder_, pattern_, latlong_, preview_, camera_, light_, scene_, sceneCamera_, sceneLight_, sceneNode_})
        if (v.contains(e->objectName())) e->setText(v.value(e->objectName()).toString());
    for (QSpinBox* b : {size_, maskHeight_, threads_})
        if (v.contains(b->objectName())) b->setValue(v.value(b->objectName()).toInt());
    resume_->setChecked(v.value(resume_->objectName()).toBool());
    patternEdited_ = v.value(QStringLiteral("patternEdited")).toBool();
    return true;
}

void ExportDialog::closeEvent(QCloseEvent* event) {
    // Closing hides; a running bake goes on and reports in the status bar.
    storeSettings();
    QDialog::closeEvent(event);
}

}  // namespace glint::ui
