// The 3D preview (glint/ui/preview/preview_widget.hpp).
#include "glint/ui/preview/preview_widget.hpp"

#include <algorithm>
#include <cmath>

#include <QCheckBox>
#include <QComboBox>
#include <QElapsedTimer>
#include <QKeyEvent>
#include <QLabel>
#include <QMouseEvent>
#include <QLineF>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QPainter>
#include <QToolBar>
#include <QVBoxLayout>
#include <QWheelEvent>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>
#include <glm/vec4.hpp>

#include "glint/error.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/pose_fit.hpp"
#include "glint/math/angles.hpp"
#include "glint/math/texture_space.hpp"
#include "glint/ui/document/document_helpers.hpp"
#include "glint/ui/document/document_session.hpp"
#include "glint/ui/document/pose_edits.hpp"
#include "glint/ui/tool_strip.hpp"
#include "glint/ui/preview/light_widget.hpp"

namespace glint::ui {

namespace {
constexpr double kDeg = kPi / 180.0;
double degrees(double radians) { return radians / kDeg; }
}  // namespace

PreviewWidget::PreviewWidget(DocumentSession* session, QWidget* parent) : QOpenGLWidget(parent), session_(session) {
    setObjectName(QStringLiteral("preview"));
    setFocusPolicy(Qt::StrongFocus);
    setMinimumSize(240, 180);
    settings_.cubeSize = 512;
    settings_.guideSphere = true;

    readout_ = new QLabel(this);
    readout_->setObjectName(QStringLiteral("previewReadout"));
    readout_->setAttribute(Qt::WA_TransparentForMouseEvents);
    readout_->setStyleSheet(QStringLiteral(
        "QLabel { background: rgba(20, 21, 25, 170); color: #e6e8ee; padding: 4px 6px; border-radius: 3px;"
        " font-family: monospace; font-size: 11px; }"));
    readout_->move(8, 8);
    cameraBadge_ = new QLabel(this);
    cameraBadge_->setObjectName(QStringLiteral("cameraBadge"));
    cameraBadge_->setAttribute(Qt::WA_TransparentForMouseEvents);
    light_ = new LightWidget(session_, this);

    // An edit that changes no pixel (a node moved in the node editor, the document renamed)
    // draws no frame.
    connect(session_, &DocumentSession::documentEdited, this, [this](const DocumentChange& change) {
        if (change.changesHighlight()) changed();
    });
    connect(session_, &DocumentSession::interactionSettled, this, [this] {
        if (lastFrameDraft_) changed();   // refine the draft frame
    });
    connect(session_, &DocumentSession::currentFrameChanged, this, [this] { changed(); });
    connect(session_, &DocumentSession::pendingChanged, this, [this] { changed(); });
    connect(session_, &DocumentSession::currentNodeChanged, this, [this] { changed(); });
    connect(session_, &DocumentSession::poseDragChanged, this, [this] { changed(); });
    // Poses change no pixel but their markers.
    connect(session_, &DocumentSession::documentEdited, this, [this](const DocumentChange& change) {
        if (!change.poses.empty() && !change.changesHighlight()) changed();
    });
    connect(session_, &DocumentSession::viewRequested, this, [this](const glm::dvec3& eye) { lookFrom(eye); });
    connect(session_, &DocumentSession::meshChanged, this, [this] {
        meshDirty_ = true;
        pickPosed_.reset();
        framedOnce_ = false;
        changed();
    });
    cameraChanged();
}

PreviewWidget::~PreviewWidget() { releaseRenderer(); }

void PreviewWidget::releaseRenderer() {
    if (!renderer_) return;
    makeCurrent();
    renderer_.reset();
    doneCurrent();
}

void PreviewWidget::setSettings(const render::RenderSettings& s) {
    settings_ = s;
    update();
}

void PreviewWidget::setFollowsView(bool on) {
    if (on == followView_) return;
    followView_ = on;
    cameraChanged();
    emit followsViewChanged(on);
}

void PreviewWidget::setOrbit(const Orbit& orbit) {
    orbit_ = orbit;
    orbit_.elevation = std::clamp(orbit_.elevation, -89.9, 89.9);
    orbit_.distance = std::max(orbit_.distance, 1e-3);
    framedOnce_ = true;
    cameraChanged();
}

render::ViewCamera PreviewWidget::viewCamera() const {
    render::ViewCamera c;
    const double az = orbit_.azimuth * kDeg, el = orbit_.elevation * kDeg;
    c.target = orbit_.target;
    c.eye = orbit_.target + orbit_.distance * glm::dvec3(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
    c.up = {0.0, 1.0, 0.0};
    c.fovYDegrees = orbit_.fovY;
    // The orbit is model-local; the mesh is drawn through the shot's model transform, as
    // glint render draws it (docs/conventions.md, "The model transform").
    try {
        if (const std::shared_ptr<const Evaluated> ev = session_->displayed()) c.model = ev->sceneState.model;
    } catch (const std::exception&) {
    }
    return c;
}

void PreviewWidget::cameraChanged() {
    session_->setViewEye(followView_ ? std::optional<glm::dvec3>(viewCamera().eye) : std::nullopt);
    changed();
}

// The read-out and the camera badge are children of this widget with translucent
// backgrounds: repainting one repaints the view under it, which runs paintGL. So they are
// set when something changes, before the frame, in the same event-loop pass as the frame;
// set from inside paintGL they would ask for another frame after every frame (the preview
// redrew itself for ever, about 7 frames a second on llvmpipe, before issue 14).
void PreviewWidget::changed() {
    refreshOverlays();
    update();
}

bool PreviewWidget::draftFrame() const { return draftWhileDragging_ && session_->interactionActive(); }

void PreviewWidget::refreshOverlays() {
    if (!renderer_ || !renderer_->hasMesh()) return;   // paintGL says why
    try {
        const std::shared_ptr<const Evaluated> ev = session_->displayed();
        updateReadout(*ev);
        updateCameraBadge(*ev);
    } catch (const std::exception&) {
        // paintGL shows why the document doesn't evaluate
    }
    updateMarkers();
}

void PreviewWidget::frameMesh() {
    const MeshData* mesh = session_->mesh();
    if (!mesh) return;
    const Aabb box = boundingBox(*mesh);
    if (box.empty()) return;
    orbit_.target = box.centre();
    const double radius = 0.5 * glm::length(box.size());
    const double aspect = static_cast<double>(std::max(1, width())) / std::max(1, height());
    const double halfY = 0.5 * orbit_.fovY * kDeg;
    const double halfX = std::atan(std::tan(halfY) * aspect);
    orbit_.distance = radius / std::sin(std::min(halfX, halfY)) * 1.02;
    framedOnce_ = true;
    cameraChanged();
}

void PreviewWidget::viewFront() {
    orbit_.azimuth = 0.0;
    orbit_.elevation = 0.0;
    cameraChanged();
}
void PreviewWidget::viewSide() {
    orbit_.azimuth = 90.0;
    orbit_.elevation = 0.0;
    cameraChanged();
}
void PreviewWidget::viewTop() {
    orbit_.azimuth = 0.0;
    orbit_.elevation = 89.9;
    cameraChanged();
}

void PreviewWidget::viewFromSceneCamera() {
    try {
        const Evaluated ev = session_->evaluateNow();
        const render::FrameInputs in = render::frameInputs(ev, orbit_.fovY);
        const glm::dvec3 d = in.camera.eye - in.camera.target;
        const double len = glm::length(d);
        if (len <= 0.0) return;
        orbit_.target = in.camera.target;
        orbit_.distance = len;
        orbit_.elevation = degrees(std::asin(std::clamp(d.y / len, -1.0, 1.0)));
        orbit_.azimuth = degrees(std::atan2(d.x, d.z));
        framedOnce_ = true;
        cameraChanged();
    } catch (const InputError& e) {
        emit statusMessage(QString::fromStdString(e.diagnostics().front().format()));
    }
}

void PreviewWidget::viewShotDirection() {
    try {
        const Evaluated ev = session_->evaluateNow();
        const glm::dvec3 d = ev.scene.eye - ev.sphere.origin;
        const double len = glm::length(d);
        if (!(len > 0.0)) return;
        orbit_.target = ev.sphere.origin;
        orbit_.elevation = degrees(std::asin(std::clamp(d.y / len, -1.0, 1.0)));
        orbit_.azimuth = degrees(std::atan2(d.x, d.z));
        framedOnce_ = true;
        cameraChanged();
    } catch (const InputError&) {
        // a document that doesn't evaluate keeps the framed view
    }
}

void PreviewWidget::setSceneCameraFromView() { writeViewIntoShot(false); }
void PreviewWidget::keyViewIntoShot() { writeViewIntoShot(true); }

void PreviewWidget::writeViewIntoShot(bool key) {
    const render::ViewCamera c = viewCamera();
    const double frame = session_->currentFrame();
    try {
        std::vector<std::string> keyed;
        session_->edit(key ? tr("Key view into shot") : tr("Scene camera from view"),
                       [&](Document& d) { keyed = writeViewIntoScene(d, frame, c.eye, c.target, key); });
        emit statusMessage(keyed.empty() ? tr("The scene camera is now this view")
                                         : tr("Keyed the view into the shot camera at frame %1 (%2)")
                                               .arg(frame, 0, 'g', 6)
                                               .arg(QString::fromStdString(keyed.front().substr(0, keyed.front().rfind('.')))));
    } catch (const InputError& e) {
        emit statusMessage(QString::fromStdString(e.diagnostics().front().format()));
    }
}

QString PreviewWidget::drivingCamera() const {
    if (!followView_) return QStringLiteral("shot");
    return session_->viewShotDifference() ? QStringLiteral("view") : QStringLiteral("view=shot");
}

QString PreviewWidget::cameraBadgeText() const { return badgeText_; }

void PreviewWidget::updateCameraBadge(const Evaluated& ev) {
    const QString which = !followView_                                  ? QStringLiteral("shot")
                          : DocumentSession::viewShotDifference(ev)     ? QStringLiteral("view")
                                                                       : QStringLiteral("view=shot");
    // Restyled only when it says something else or the view's width changed: a style
    // sheet set again repaints the badge, and so the view under it.
    const QString state = which + QLatin1Char('/') + QString::number(width()) + (compact_ ? QStringLiteral("/c") : QString());
    if (state == badgeState_) return;
    badgeState_ = state;
    QString text, style;
    QString tip;
    if (which == QStringLiteral("shot")) {
        text = tr("● Shot camera drives the highlight");
        tip = tr("Follows view is off: the document's scene camera drives du, dv, as in the bake");
        style = QStringLiteral("background: rgba(30, 80, 45, 200); color: #d8f5df;");
    } else if (which == QStringLiteral("view=shot")) {
        text = tr("● View drives the highlight = shot camera");
        tip = tr("The view drives du, dv, and the shot camera (what bakes) puts every layer at the same place");
        style = QStringLiteral("background: rgba(30, 60, 90, 200); color: #dce9f7;");
    } else {
        text = tr("● View camera drives the highlight ≠ shot camera (bake): Ctrl+Alt+0 keys it");
        tip = tr("The bake uses the shot camera, which puts the highlight elsewhere at this frame. View ▸ Key View "
                 "into Shot (Ctrl+Alt+0) keys this view into the shot; untick Follows view to see the shot's highlight.");
        style = QStringLiteral("background: rgba(120, 60, 10, 220); color: #ffe3c4;");
    }
    badgeText_ = text;
    if (compact_) {
        // Short, the whole sentence in the tool tip.
        tip = text + QStringLiteral("\n") + tip;
        text = which == QStringLiteral("shot") ? tr("● shot camera") : which == QStringLiteral("view=shot") ? tr("● view = shot") : tr("● view ≠ shot");
    }
    cameraBadge_->setToolTip(tip);
    cameraBadge_->setText(text);
    cameraBadge_->setProperty("camera", which);
    cameraBadge_->setStyleSheet(QStringLiteral("QLabel { %1 padding: %2; border-radius: 3px; font-size: %3px; }")
                                    .arg(style, compact_ ? QStringLiteral("1px 4px") : QStringLiteral("3px 6px"))
                                    .arg(compact_ ? 10 : 11));
    // One line where it fits, wrapped to the view's width where it doesn't.
    const int avail = std::max(120, width() - 16);
    cameraBadge_->setWordWrap(false);
    cameraBadge_->setMinimumSize(0, 0);
    cameraBadge_->setMaximumSize(QWIDGETSIZE_MAX, QWIDGETSIZE_MAX);
    cameraBadge_->adjustSize();
    if (cameraBadge_->width() > avail) {
        cameraBadge_->setWordWrap(true);
        cameraBadge_->setFixedSize(avail, cameraBadge_->heightForWidth(avail));
    }
    placeCameraBadge();
}

// At the top right; under the read-out where the view is too narrow for both side by side.
void PreviewWidget::placeCameraBadge() {
    const int x = std::max(8, width() - cameraBadge_->width() - 8);
    const QRect r = readout_->geometry();
    const int y = !readout_->text().isEmpty() && x < r.right() + 8 ? r.bottom() + 6 : 8;
    if (cameraBadge_->pos() != QPoint(x, y)) cameraBadge_->move(x, y);
}

glm::dvec3 PreviewWidget::currentOrigin() const {
    try {
        return session_->displayed()->sphere.origin;
    } catch (const std::exception&) {
        return session_->evalContext().defaultOrigin.value_or(glm::dvec3(0.0));
    }
}

std::optional<QPointF> PreviewWidget::originOnScreen() const {
    if (!renderer_ || !renderer_->hasMesh()) return std::nullopt;
    const render::ViewCamera c = viewCamera();
    const double aspect = static_cast<double>(std::max(1, width())) / std::max(1, height());
    const glm::dmat4 m = renderer_->projectionMatrix(c, aspect) * renderer_->viewMatrix(c);
    const glm::dvec4 clip = m * glm::dvec4(currentOrigin(), 1.0);
    if (clip.w <= 0.0) return std::nullopt;
    const double x = clip.x / clip.w, y = clip.y / clip.w;
    return QPointF((x * 0.5 + 0.5) * width(), (0.5 - y * 0.5) * height());
}

void PreviewWidget::initializeGL() {
    connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, [this] {
        makeCurrent();
        renderer_.reset();
        doneCurrent();
    });
    try {
        renderer_ = std::make_unique<render::Renderer>();
        renderer_->setMaskStore(session_->maskStore());   // the masks the UV canvas draws too
        contextInfo_ = QString::fromStdString(render::Renderer::contextDescription());
        error_.clear();
        // A software rasterizer (Mesa llvmpipe) pays dearly for MSAA and for rebuilding the
        // cube map on every edit: there the preview starts without MSAA and with the direct
        // lookup, which shows the same highlight (docs/studio.md, docs/PERFORMANCE.md).
        if (contextInfo_.contains(QStringLiteral("llvmpipe")) || contextInfo_.contains(QStringLiteral("softpipe"))) {
            settings_.samples = 1;
            settings_.lookup = render::HighlightLookup::Direct;
            contextInfo_ += tr(" — software GL: MSAA off, direct lookup");
        }
    } catch (const std::exception& e) {
        renderer_.reset();
        error_ = QString::fromUtf8(e.what());
        contextInfo_ = tr("no renderer: %1").arg(error_);
    }
    meshDirty_ = true;
    emit contextReady(contextInfo_);
}

void PreviewWidget::resizeGL(int, int) {
    // A small view keeps its overlays small: a one-line read-out, a short badge, a small
    // light ball (their full texts are their tool tips).
    const bool compact = width() < kCompactWidth || height() < kCompactHeight;
    if (compact != compact_) {
        compact_ = compact;
        light_->setCompact(compact);
        badgeState_.clear();
        refreshOverlays();
    }
    light_->move(8, height() - light_->height() - 8);
    placeCameraBadge();
}

void PreviewWidget::paintGL() {
    QElapsedTimer timer;
    timer.start();
    QOpenGLFunctions* gl = context()->functions();
    if (!renderer_) {
        gl->glClearColor(0.3f, 0.1f, 0.1f, 1.0f);
        gl->glClear(GL_COLOR_BUFFER_BIT);
        readoutText_.clear();
        readout_->setText(tr("The preview needs OpenGL 4.1 core:\n%1").arg(error_));
        readout_->adjustSize();
        return;
    }
    if (meshDirty_) {
        meshDirty_ = false;
        if (const MeshData* mesh = session_->mesh()) {
            try {
                // A character moving at this frame is skinned by the renderer (docs/characters.md).
                const Character* c = session_->character();
                renderer_->setMesh(*mesh, c && !c->skin.empty() ? &c->skin : nullptr);
                for (const std::string& w : renderer_->warnings()) emit statusMessage(QString::fromStdString(w));
            } catch (const std::exception& e) {
                emit statusMessage(tr("The preview can't show the mesh: %1").arg(QString::fromUtf8(e.what())));
            }
        }
        if (!framedOnce_) {
            // First view of a mesh: framed on it, from the shot camera's direction around
            // O — du, dv depend only on that direction, so what you see first is what bakes.
            frameMesh();
            viewShotDirection();
        }
    }
    const qreal dpr = devicePixelRatioF();
    const render::RenderTarget target{defaultFramebufferObject(), static_cast<int>(std::lround(width() * dpr)),
                                      static_cast<int>(std::lround(height() * dpr))};
    if (!renderer_->hasMesh()) {
        gl->glClearColor(0.2f, 0.21f, 0.24f, 1.0f);
        gl->glClear(GL_COLOR_BUFFER_BIT);
        readoutText_.clear();
        readout_->setText(tr("No mesh: File ▸ Import Mesh…"));
        readout_->adjustSize();
        return;
    }
    try {
        const std::shared_ptr<const Evaluated> evaluated = session_->displayed();
        const Evaluated& ev = *evaluated;
        render::FrameInputs in = render::frameInputs(ev, orbit_.fovY);
        in.camera = viewCamera();
        in.deformation = session_->deformationNow(ev);
        render::RenderSettings s = settings_;
        s.highlightSubMesh = session_->highlightSubMesh();
        if (const CharacterRig* rig = session_->rig()) {
            s.highlightSubMeshes = rig->hair();
            if (s.guideSphereRadius <= 0.0) s.guideSphereRadius = rig->hairRadius();   // around the hair, not the body
        }
        // While a drag is in progress: the direct lookup on masks at the UV canvas's
        // resolution (the canvas has rasterized them already, into the same store); the
        // full frame follows when the drag settles.
        const bool draft = draftFrame();
        if (draft) {
            s.lookup = render::HighlightLookup::Direct;
            s.maskHeight = DocumentSession::kCanvasMaskHeight;
        }
        renderer_->render(in, s, target);
        lastFrameMs_ = static_cast<double>(timer.nsecsElapsed()) / 1e6;
        if (draft != lastFrameDraft_) {
            lastFrameDraft_ = draft;
            emit statusMessage(draft ? tr("Preview: draft while dragging (direct lookup, masks %1 × %2); refines when the mouse stops")
                                           .arg(2 * DocumentSession::kCanvasMaskHeight)
                                           .arg(DocumentSession::kCanvasMaskHeight)
                                     : tr("Preview refined"));
        }
        // The same texts refreshOverlays() set before this frame: no change, no repaint.
        updateReadout(ev);
        updateCameraBadge(ev);
        paintMarkers();
        emit frameRendered(lastFrameMs_);
    } catch (const InputError& e) {
        gl->glBindFramebuffer(GL_FRAMEBUFFER, defaultFramebufferObject());
        gl->glClearColor(0.25f, 0.12f, 0.12f, 1.0f);
        gl->glClear(GL_COLOR_BUFFER_BIT);
        readoutText_.clear();
        readout_->setText(tr("The document doesn't evaluate:\n%1").arg(QString::fromStdString(e.diagnostics().front().format())));
        readout_->adjustSize();
    } catch (const std::exception& e) {
        readoutText_.clear();
        readout_->setText(tr("Render failed: %1").arg(QString::fromUtf8(e.what())));
        readout_->adjustSize();
    }
}

QString PreviewWidget::readout() const { return readoutText_.isEmpty() ? readout_->text() : readoutText_; }

std::vector<QRect> PreviewWidget::overlayRects() const {
    std::vector<QRect> out;
    for (const QWidget* w : {static_cast<const QWidget*>(readout_), static_cast<const QWidget*>(cameraBadge_),
                             static_cast<const QWidget*>(light_)})
        if (w->isVisible() && !(w == readout_ && readout_->text().isEmpty())) out.push_back(w->geometry());
    return out;
}

void PreviewWidget::updateReadout(const Evaluated& ev) {
    QString text;
    try {
        const Angles e = anglesAround(ev.scene.eye, ev.sphere.origin);
        const Angles l = anglesOf(lightVector(ev.scene.light, ev.sphere.origin));
        text = QStringLiteral("frame %1   %2\n").arg(ev.frame, 0, 'g', 6).arg(followView_ ? tr("view drives du, dv") : tr("scene camera drives du, dv"));
        text += QStringLiteral("θ(e) %1°  θy(e) %2°\nθ(l) %3°  θy(l) %4°")
                    .arg(degrees(e.theta), 7, 'f', 1)
                    .arg(degrees(e.thetaY), 6, 'f', 1)
                    .arg(degrees(l.theta), 7, 'f', 1)
                    .arg(degrees(l.thetaY), 6, 'f', 1);
        const QString current = session_->currentNode();
        for (const LayerSpec& layer : ev.sphere.layers) {
            const Offset o = computeOffset(layer.motion, ev.scene.eye, ev.scene.light, ev.sphere.origin);
            const bool mark = QString::fromStdString(layer.name) == current;
            text += QStringLiteral("\n%1%2  du %3  dv %4")
                        .arg(mark ? QStringLiteral("▸ ") : QStringLiteral("  "), QString::fromStdString(layer.name))
                        .arg(o.du, 7, 'f', 4)
                        .arg(o.dv, 7, 'f', 4);
        }
        // The frame time is in the status bar: a text that changed every frame would
        // repaint this label, and so the view, after every frame.
        if (draftFrame()) text += tr("\n(draft while dragging)");
        if (tool_ == PreviewTool::Pose) text += tr("\nPose: drag a highlight on the hair");
    } catch (const std::exception&) {
    }
    readoutText_ = text;
    if (compact_) {
        // A small view: one line, the frame and the current layer's shift; all of it in the tool tip.
        const QString current = session_->currentNode();
        QString line = QStringLiteral("frame %1").arg(ev.frame, 0, 'g', 6);
        for (const LayerSpec& layer : ev.sphere.layers) {
            const bool shown = QString::fromStdString(layer.name) == current ||
                               (current.isEmpty() && &layer == &ev.sphere.layers.front());
            if (!shown) continue;
            const Offset o = computeOffset(layer.motion, ev.scene.eye, ev.scene.light, ev.sphere.origin);
            line += QStringLiteral("  %1 du %2 dv %3").arg(QString::fromStdString(layer.name)).arg(o.du, 0, 'f', 3).arg(o.dv, 0, 'f', 3);
        }
        if (draftFrame()) line += tr(" (draft)");
        if (tool_ == PreviewTool::Pose) line += tr("  [pose]");
        if (readout_->toolTip() != text) readout_->setToolTip(text);
        text = line;
    } else if (!readout_->toolTip().isEmpty()) {
        readout_->setToolTip({});
    }
    readout_->setText(text);
    readout_->adjustSize();
    placeCameraBadge();
}

// --- the Pose tool ------------------------------------------------------------------------

void PreviewWidget::setTool(PreviewTool tool) {
    if (tool == tool_) return;
    if (drag_ == Drag::Pose) {
        finishPoseDrag(false);
        drag_ = Drag::None;
    }
    tool_ = tool;
    setCursor(tool == PreviewTool::Pose ? Qt::PointingHandCursor : Qt::ArrowCursor);
    emit toolChanged(tool);
    emit statusMessage(tool == PreviewTool::Pose
                           ? tr("Pose: drag a highlight on the hair to where it should be from this view; pose from two "
                                "or more views, then Fit (P or Esc: back to navigating)")
                           : tr("Navigate: drag to orbit (P: Pose tool)"));
    changed();
}

glm::dvec3 PreviewWidget::drivingEye() const {
    try {
        return session_->displayed()->scene.eye;
    } catch (const std::exception&) {
        return viewCamera().eye;
    }
}

void PreviewWidget::lookFrom(const glm::dvec3& eye) {
    const glm::dvec3 o = currentOrigin();
    const glm::dvec3 d = eye - o;
    const double len = glm::length(d);
    if (!(len > 1e-9)) return;
    orbit_.target = o;
    orbit_.distance = len;
    orbit_.elevation = std::clamp(degrees(std::asin(std::clamp(d.y / len, -1.0, 1.0))), -89.9, 89.9);
    orbit_.azimuth = degrees(std::atan2(d.x, d.z));
    framedOnce_ = true;
    cameraChanged();
}

render::Ray PreviewWidget::rayAt(const QPointF& pos) const {
    const render::ViewCamera c = viewCamera();
    const double aspect = static_cast<double>(std::max(1, width())) / std::max(1, height());
    const glm::dvec2 ndc(2.0 * pos.x() / std::max(1, width()) - 1.0, 1.0 - 2.0 * pos.y() / std::max(1, height()));
    return render::rayThroughPixel(renderer_->projectionMatrix(c, aspect), renderer_->viewMatrix(c), ndc);
}

render::PickInputs PreviewWidget::pickInputs(const Evaluated& ev) const {
    render::PickInputs in;
    in.mesh = session_->mesh();
    in.highlightSubMesh = session_->highlightSubMesh();
    if (const CharacterRig* rig = session_->rig()) in.highlightSubMeshes = rig->hair();   // as paintGL draws it
    MeshDeformation d = session_->deformationNow(ev);
    if (in.mesh && !d.empty()) {
        if (!pickPosed_ || pickPosed_->joints != d.joints || pickPosed_->morphWeights != d.morphWeights)
            pickPosed_ = PosedForPick{d.joints, d.morphWeights, deformMesh(*in.mesh, session_->character()->skin, d)};
        in.mesh = &pickPosed_->mesh;
    }
    in.sphere = ev.sphere;
    in.scene = ev.scene;
    in.gamma = ev.shading.gamma;
    // The masks the frame samples (the UV canvas's while a drag is drafted, else the full ones).
    in.maskHeight = DocumentSession::kCanvasMaskHeight;
    return in;
}

std::optional<render::HighlightPick> PreviewWidget::pickAt(const QPointF& pos) const {
    if (!renderer_ || !renderer_->hasMesh() || !session_->mesh()) return std::nullopt;
    try {
        const std::shared_ptr<const Evaluated> ev = session_->displayed();
        if (!pickMasks_) pickMasks_ = std::make_unique<LayerMaskCache>(session_->maskStore());
        return render::pickHighlight(pickInputs(*ev), rayAt(pos), *pickMasks_);
    } catch (const std::exception&) {
        return std::nullopt;
    }
}

std::optional<QPointF> PreviewWidget::project(const glm::dvec3& p) const {
    if (!renderer_ || !renderer_->hasMesh()) return std::nullopt;
    const render::ViewCamera c = viewCamera();
    const double aspect = static_cast<double>(std::max(1, width())) / std::max(1, height());
    const glm::dvec4 clip = renderer_->projectionMatrix(c, aspect) * renderer_->viewMatrix(c) * glm::dvec4(p, 1.0);
    if (clip.w <= 0.0) return std::nullopt;
    return QPointF((clip.x / clip.w * 0.5 + 0.5) * width(), (0.5 - clip.y / clip.w * 0.5) * height());
}

// The grabbed spot follows the cursor on the guide sphere's canvas: the layer is shown
// shifted by the cursor's move there (u across the seam the short way).
void PreviewWidget::updatePoseDrag(const QPointF& pos) {
    if (!grab_ || !renderer_) return;
    std::shared_ptr<const Evaluated> ev;
    try {
        ev = session_->displayed();
    } catch (const std::exception&) {
        return;
    }
    const render::HighlightPick at = render::lookupUnderRay(pickInputs(*ev), rayAt(pos));
    const double du = at.uv.x - grab_->pressUv.x - std::floor(at.uv.x - grab_->pressUv.x + 0.5);
    const glm::dvec2 move(du, at.uv.y - grab_->pressUv.y);
    grab_->targetUv = {wrapU(grab_->pressUv.x + move.x), std::clamp(grab_->pressUv.y + move.y, 0.0, 1.0)};
    grab_->surface = at.onHighlightSurface && at.hit ? std::optional(at.hit->point) : std::nullopt;
    grab_->moved = grab_->moved || QLineF(pos, grab_->pressPos).length() >= 2.0;
    session_->setPoseDrag(DocumentSession::PoseDrag{grab_->layer, move});
    emit statusMessage(tr("Pose %1: Δu %2  Δv %3 at this view (release to record the pose)")
                           .arg(QString::fromStdString(grab_->layer))
                           .arg(move.x, 0, 'f', 4)
                           .arg(move.y, 0, 'f', 4));
}

void PreviewWidget::finishPoseDrag(bool record) {
    if (!grab_) return;
    const PoseGrab g = *grab_;
    grab_.reset();
    if (!record || !g.moved) {
        session_->setPoseDrag(std::nullopt);
        if (record) emit statusMessage(tr("Pose: drag the highlight to move it; a click alone records nothing"));
        return;
    }
    Pose pose;
    pose.frame = session_->currentFrame();
    pose.eye = drivingEye();
    try {
        pose.light = session_->displayed()->scene.light;
    } catch (const std::exception&) {
    }
    pose.anchor = g.anchor;
    pose.target = g.targetUv;
    pose.surface = g.surface;
    session_->setPoseDrag(std::nullopt);
    try {
        const RecordedPose r = recordPose(*session_, g.layer, pose);
        const QString layer = QString::fromStdString(g.layer);
        QString text = r.replaced ? tr("Pose %1 of %2 from this view replaced").arg(r.number).arg(layer)
                                  : tr("Pose %1 of %2 recorded").arg(r.number).arg(layer);
        text += r.count >= 2 ? tr(" — %n poses: Fit (Ctrl+Shift+F) solves α, β through them", nullptr, static_cast<int>(r.count))
                             : tr(" — pose it from another view too, then Fit");
        emit statusMessage(text);
    } catch (const InputError& e) {
        emit statusMessage(QString::fromStdString(e.diagnostics().front().format()));
    }
    session_->endInteraction();
}

// Where the current layer's poses are on the hair now, and how far the layer's weights
// put its spot from each (computed when something changed, drawn with every frame).
void PreviewWidget::updateMarkers() {
    if (!renderer_ || !renderer_->hasMesh()) {
        markers_.clear();
        markersFor_.reset();
        return;
    }
    const render::ViewCamera camera = viewCamera();
    const double aspect = static_cast<double>(std::max(1, width())) / std::max(1, height());
    const glm::dmat4 view = renderer_->viewMatrix(camera);
    const MarkersFor now{session_->revision(), width(), height(), renderer_->projectionMatrix(camera, aspect) * view};
    if (markersFor_ == now) return;
    markersFor_ = now;
    markers_.clear();
    const Document& doc = session_->document();
    const std::string layer = editedLayer(doc, session_->currentNode().toStdString());
    const Node* node = layer.empty() ? nullptr : doc.findNode(layer);
    if (!node || node->poses.empty()) return;
    std::vector<PoseResidual> residuals;
    try {
        residuals = poseResiduals(session_->displayedDocument(), layer, session_->evalContext());
    } catch (const std::exception&) {
    }
    // The eye where the pose's spot is: model-local, as the mesh and the spot are.
    const glm::dvec3 eye(glm::inverse(view) * glm::dvec4(0.0, 0.0, 0.0, 1.0));
    for (std::size_t i = 0; i < node->poses.size(); ++i) {
        const Pose& pose = node->poses[i];
        if (!pose.surface) continue;
        const auto at = project(*pose.surface);
        if (!at) continue;
        PoseMarker m;
        m.index = i;
        m.at = *at;
        m.residual = i < residuals.size() ? residuals[i].distance : -1.0;
        // Hidden when the mesh is nearer along the line of sight.
        if (const MeshData* mesh = session_->mesh()) {
            const glm::dvec3 d = *pose.surface - eye;
            const double len = glm::length(d);
            if (len > 1e-9) {
                const auto hit = render::intersectMesh(*mesh, render::Ray{eye, d / len});
                m.hidden = hit && hit->distance < len - 1e-3 * len;
            }
        }
        markers_.push_back(m);
    }
}

void PreviewWidget::paintMarkers() {
    if (markers_.empty()) return;
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    QFont f = font();
    f.setPointSizeF(std::max(7.0, f.pointSizeF() * 0.85));
    p.setFont(f);
    for (const PoseMarker& m : markers_) {
        // Green where the layer passes through the pose (within 0.01 canvas units), orange elsewhere.
        const bool met = m.residual >= 0.0 && m.residual < 0.01;
        QColor c = met ? QColor(120, 230, 150) : QColor(255, 170, 70);
        c.setAlpha(m.hidden ? 90 : 235);
        p.setPen(QPen(QColor(15, 15, 18, m.hidden ? 80 : 200), 3.0));
        p.setBrush(Qt::NoBrush);
        p.drawEllipse(m.at, 6.0, 6.0);
        p.setPen(QPen(c, 1.6));
        p.drawEllipse(m.at, 6.0, 6.0);
        p.drawLine(m.at + QPointF(-9, 0), m.at + QPointF(-4, 0));
        p.drawLine(m.at + QPointF(4, 0), m.at + QPointF(9, 0));
        const QString label = m.residual >= 0.0 ? QStringLiteral("%1  %2").arg(m.index + 1).arg(m.residual, 0, 'f', 3)
                                                : QString::number(m.index + 1);
        p.setPen(QColor(10, 10, 12, m.hidden ? 80 : 190));
        p.drawText(m.at + QPointF(10, -7), label);
        p.setPen(c);
        p.drawText(m.at + QPointF(9, -8), label);
    }
}

// --- navigation -------------------------------------------------------------------------

void PreviewWidget::mousePressEvent(QMouseEvent* event) {
    setFocus(Qt::MouseFocusReason);
    last_ = event->position();
    const Qt::MouseButton b = event->button();
    const Qt::KeyboardModifiers mods = event->modifiers();
    drag_ = Drag::None;
    if (nav_ == NavigationStyle::Maya) {
        if (mods & Qt::AltModifier) {
            drag_ = b == Qt::LeftButton ? Drag::Orbit : b == Qt::MiddleButton ? Drag::Pan : b == Qt::RightButton ? Drag::Zoom : Drag::None;
            return;
        }
        if (b == Qt::MiddleButton) drag_ = Drag::Pan;
    } else {
        if (b == Qt::MiddleButton || b == Qt::LeftButton) {
            drag_ = (mods & Qt::ShiftModifier) ? Drag::Pan : (mods & Qt::ControlModifier) ? Drag::Zoom : Drag::Orbit;
        }
        if (b == Qt::RightButton) drag_ = Drag::Pan;
    }
    // The Pose tool: a plain left press on a highlight grabs it; elsewhere the view orbits.
    if (tool_ == PreviewTool::Pose && b == Qt::LeftButton && !(mods & (Qt::AltModifier | Qt::ShiftModifier | Qt::ControlModifier))) {
        std::optional<render::HighlightPick> pick = pickAt(event->position());
        // A few pixels' slack around the cursor: a thin ring is easy to miss by one.
        for (const QPointF d : {QPointF(4, 0), QPointF(-4, 0), QPointF(0, 4), QPointF(0, -4)}) {
            if (pick && pick->layer) break;
            pick = pickAt(event->position() + d);
        }
        if (pick && pick->layer) {
            PoseGrab g;
            g.layer = pick->layer->name;
            g.anchor = pick->layer->anchor;
            g.pressUv = pick->uv;
            g.targetUv = pick->uv;
            g.shift = {pick->layer->offset.du, pick->layer->offset.dv};
            if (pick->hit) g.surface = pick->hit->point;
            g.pressPos = event->position();
            grab_ = g;
            drag_ = Drag::Pose;
            session_->setCurrentNode(QString::fromStdString(g.layer));
            emit statusMessage(tr("Pose %1: drag it to where it should be from this view and light; Esc cancels")
                                   .arg(QString::fromStdString(g.layer)));
            return;
        }
    }
    // A plain left press on the O handle drags the guide-sphere centre.
    if (b == Qt::LeftButton && settings_.guideSphere && !(mods & (Qt::AltModifier | Qt::ShiftModifier | Qt::ControlModifier))) {
        if (const auto o = originOnScreen()) {
            const QPointF d = *o - event->position();
            if (std::hypot(d.x(), d.y()) <= 12.0 && outputSphere(session_->document())) {
                drag_ = Drag::Origin;
                interaction_ = session_->newInteraction();
                dragOriginStart_ = currentOrigin();
                dragPressPos_ = event->position();
                return;
            }
        }
    }
    if (nav_ == NavigationStyle::Maya && b == Qt::LeftButton && drag_ == Drag::None) drag_ = Drag::Orbit;
}

void PreviewWidget::mouseMoveEvent(QMouseEvent* event) {
    const QPointF p = event->position();
    const QPointF d = p - last_;
    last_ = p;
    const render::ViewCamera c = viewCamera();
    const glm::dvec3 forward = glm::normalize(c.target - c.eye);
    const glm::dvec3 right = glm::normalize(glm::cross(forward, glm::dvec3(0.0, 1.0, 0.0)));
    const glm::dvec3 up = glm::cross(right, forward);
    const double unitsPerPixel = 2.0 * orbit_.distance * std::tan(0.5 * orbit_.fovY * kDeg) / std::max(1, height());
    switch (drag_) {
        case Drag::Orbit:
            orbit_.azimuth -= d.x() * 0.4;
            orbit_.elevation = std::clamp(orbit_.elevation + d.y() * 0.4, -89.9, 89.9);
            cameraChanged();
            break;
        case Drag::Pan:
            orbit_.target += (-d.x() * right + d.y() * up) * unitsPerPixel;
            cameraChanged();
            break;
        case Drag::Zoom:
            orbit_.distance = std::max(1e-3, orbit_.distance * std::pow(1.01, d.y() - d.x()));
            cameraChanged();
            break;
        case Drag::Origin: {
            const double depth = glm::dot(dragOriginStart_ - c.eye, forward);
            const double k = 2.0 * depth * std::tan(0.5 * orbit_.fovY * kDeg) / std::max(1, height());
            const QPointF total = p - dragPressPos_;
            const glm::dvec3 o = dragOriginStart_ + (total.x() * right - total.y() * up) * k;
            const auto sphere = outputSphere(session_->document());
            if (!sphere) break;
            try {
                session_->edit(tr("Move guide sphere centre"), [&](Document& doc) { doc.setParam(*sphere, "center", o); },
                               interaction_);
            } catch (const InputError& e) {
                emit statusMessage(QString::fromStdString(e.diagnostics().front().format()));
            }
            emit statusMessage(QStringLiteral("O = (%1, %2, %3)").arg(o.x, 0, 'f', 3).arg(o.y, 0, 'f', 3).arg(o.z, 0, 'f', 3));
            break;
        }
        case Drag::Pose:
            updatePoseDrag(p);
            break;
        case Drag::None:
            break;
    }
}

void PreviewWidget::mouseReleaseEvent(QMouseEvent*) {
    if (drag_ == Drag::Pose) finishPoseDrag(true);
    drag_ = Drag::None;
    if (interaction_ != 0) session_->endInteraction();
    interaction_ = 0;
}

void PreviewWidget::wheelEvent(QWheelEvent* event) {
    const double steps = event->angleDelta().y() / 120.0;
    orbit_.distance = std::max(1e-3, orbit_.distance * std::pow(0.88, steps));
    cameraChanged();
    event->accept();
}

void PreviewWidget::keyPressEvent(QKeyEvent* event) {
    if (drag_ == Drag::Pose && event->key() == Qt::Key_Escape) {
        finishPoseDrag(false);
        drag_ = Drag::None;
        return;
    }
    if (event->modifiers() & (Qt::ControlModifier | Qt::AltModifier | Qt::MetaModifier)) {
        QOpenGLWidget::keyPressEvent(event);
        return;
    }
    switch (event->key()) {
        case Qt::Key_P: setTool(tool_ == PreviewTool::Pose ? PreviewTool::Navigate : PreviewTool::Pose); return;
        case Qt::Key_Escape:
            if (tool_ == PreviewTool::Pose) {
                setTool(PreviewTool::Navigate);
                return;
            }
            break;
        case Qt::Key_F: frameMesh(); return;
        case Qt::Key_1: viewFront(); return;
        case Qt::Key_3: viewSide(); return;
        case Qt::Key_7: viewTop(); return;
        case Qt::Key_0: viewFromSceneCamera(); return;
        default: QOpenGLWidget::keyPressEvent(event);
    }
}

// ---------------------------------------------------------------------------------------
// PreviewPanel

PreviewPanel::PreviewPanel(DocumentSession* session, QWidget* parent)
    : QWidget(parent), preview_(new PreviewWidget(session, this)) {
    setObjectName(QStringLiteral("previewPanel"));
    auto* bar = new ToolStrip(this);
    bar->setObjectName(QStringLiteral("previewToolBar"));
    toolBar_ = bar;
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(0);
    layout->addWidget(bar);
    layout->addWidget(preview_, 1);

    const auto add = [&](const QString& text, const QString& tip, auto&& fn) {
        QAction* a = bar->addAction(text);
        a->setToolTip(tip);
        connect(a, &QAction::triggered, preview_, fn);
        return a;
    };
    poseAction_ = bar->addAction(tr("Pose"));
    poseAction_->setObjectName(QStringLiteral("poseTool"));
    poseAction_->setCheckable(true);
    poseAction_->setToolTip(tr("Pose tool (P): drag a highlight on the hair to where it should be from this view; "
                               "each drag records a pose of the layer for Fit"));
    connect(poseAction_, &QAction::toggled, preview_,
            [this](bool on) { preview_->setTool(on ? PreviewTool::Pose : PreviewTool::Navigate); });
    connect(preview_, &PreviewWidget::toolChanged, this, [this](PreviewTool t) { poseAction_->setChecked(t == PreviewTool::Pose); });
    fitAction_ = bar->addAction(tr("Fit"));
    fitAction_->setObjectName(QStringLiteral("fitPosesAction"));
    fitAction_->setToolTip(tr("Fit the current layer's α_v, α_l, β_v, β_l through its poses (Ctrl+Shift+F); keys nothing"));
    connect(fitAction_, &QAction::triggered, this, &PreviewPanel::fitRequested);
    bar->addSeparator();
    add(tr("Frame"), tr("Frame the mesh (F)"), &PreviewWidget::frameMesh);
    add(tr("Front"), tr("Front view (1)"), &PreviewWidget::viewFront);
    add(tr("Side"), tr("Side view (3)"), &PreviewWidget::viewSide);
    add(tr("Top"), tr("Top view (7)"), &PreviewWidget::viewTop);
    add(tr("Scene cam"), tr("Look through the document's scene camera (0)"), &PreviewWidget::viewFromSceneCamera);
    add(tr("Set cam"), tr("Write this view into the document's scene camera (undoable; keys where the camera is animated)"),
        &PreviewWidget::setSceneCameraFromView);
    add(tr("Key cam"),
        tr("Key this view into the shot camera at the current frame, so the bake sees what you see (Ctrl+Alt+0, undoable)"),
        &PreviewWidget::keyViewIntoShot);
    bar->addSeparator();

    auto* view = new QComboBox(bar);
    view->setObjectName(QStringLiteral("debugView"));
    for (const render::DebugView v : render::allDebugViews())
        view->addItem(QString::fromUtf8(render::debugViewName(v).data(), static_cast<qsizetype>(render::debugViewName(v).size())),
                      static_cast<int>(v));
    view->setToolTip(tr("Debug view: final, highlight only, diffuse only, true / pseudo / blended normals"));
    bar->addWidget(view);
    connect(view, &QComboBox::activated, this, [this, view](int i) {
        preview_->settings().view = static_cast<render::DebugView>(view->itemData(i).toInt());
        preview_->update();
    });
    auto* lookup = new QComboBox(bar);
    lookup->setObjectName(QStringLiteral("lookup"));
    lookup->addItem(tr("cube map"), static_cast<int>(render::HighlightLookup::CubeMap));
    lookup->addItem(tr("direct"), static_cast<int>(render::HighlightLookup::Direct));
    lookup->setToolTip(tr("Highlight lookup: through the cube map, or directly from the masks"));
    bar->addWidget(lookup);
    connect(lookup, &QComboBox::activated, this, [this, lookup](int i) {
        preview_->settings().lookup = static_cast<render::HighlightLookup>(lookup->itemData(i).toInt());
        preview_->update();
    });
    connect(preview_, &PreviewWidget::contextReady, this, [this, lookup] {
        lookup->setCurrentIndex(lookup->findData(static_cast<int>(preview_->settings().lookup)));
    });
    auto* sphere = new QCheckBox(tr("Sphere"), bar);
    sphere->setObjectName(QStringLiteral("showSphere"));
    sphere->setChecked(preview_->settings().guideSphere);
    sphere->setToolTip(tr("Show the guide sphere; drag its centre O to move it"));
    bar->addWidget(sphere);
    connect(sphere, &QCheckBox::toggled, this, [this](bool on) {
        preview_->settings().guideSphere = on;
        preview_->update();
    });
    auto* follow = new QCheckBox(tr("Follows view"), bar);
    follow->setObjectName(QStringLiteral("followView"));
    follow->setChecked(preview_->followsView());
    follow->setToolTip(tr("On: the highlight follows this view's camera. Off: the document's scene camera drives it."));
    bar->addWidget(follow);
    connect(follow, &QCheckBox::toggled, preview_, &PreviewWidget::setFollowsView);
    connect(preview_, &PreviewWidget::followsViewChanged, follow, [follow](bool on) {
        if (follow->isChecked() != on) follow->setChecked(on);
    });
}

}  // namespace glint::ui
