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
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QToolBar>
#include <QVBoxLayout>
#include <QWheelEvent>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include "glint/error.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/math/angles.hpp"
#include "glint/ui/document/document_helpers.hpp"
#include "glint/ui/document/document_session.hpp"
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
    connect(session_, &DocumentSession::meshChanged, this, [this] {
        meshDirty_ = true;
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
    followView_ = on;
    cameraChanged();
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

QString PreviewWidget::cameraBadgeText() const { return cameraBadge_->text(); }

void PreviewWidget::updateCameraBadge(const Evaluated& ev) {
    const QString which = !followView_                                  ? QStringLiteral("shot")
                          : DocumentSession::viewShotDifference(ev)     ? QStringLiteral("view")
                                                                       : QStringLiteral("view=shot");
    // Restyled only when it says something else or the view's width changed: a style
    // sheet set again repaints the badge, and so the view under it.
    const QString state = which + QLatin1Char('/') + QString::number(width());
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
    cameraBadge_->setToolTip(tip);
    cameraBadge_->setText(text);
    cameraBadge_->setProperty("camera", which);
    cameraBadge_->setStyleSheet(QStringLiteral("QLabel { %1 padding: 3px 6px; border-radius: 3px; font-size: 11px; }").arg(style));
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
        readout_->setText(tr("The preview needs OpenGL 4.1 core:\n%1").arg(error_));
        readout_->adjustSize();
        return;
    }
    if (meshDirty_) {
        meshDirty_ = false;
        if (const MeshData* mesh = session_->mesh()) {
            try {
                renderer_->setMesh(*mesh);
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
        readout_->setText(tr("No mesh: File ▸ Import Mesh…"));
        readout_->adjustSize();
        return;
    }
    try {
        const std::shared_ptr<const Evaluated> evaluated = session_->displayed();
        const Evaluated& ev = *evaluated;
        render::FrameInputs in = render::frameInputs(ev, orbit_.fovY);
        in.camera = viewCamera();
        render::RenderSettings s = settings_;
        s.highlightSubMesh = session_->highlightSubMesh();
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
        emit frameRendered(lastFrameMs_);
    } catch (const InputError& e) {
        gl->glBindFramebuffer(GL_FRAMEBUFFER, defaultFramebufferObject());
        gl->glClearColor(0.25f, 0.12f, 0.12f, 1.0f);
        gl->glClear(GL_COLOR_BUFFER_BIT);
        readout_->setText(tr("The document doesn't evaluate:\n%1").arg(QString::fromStdString(e.diagnostics().front().format())));
        readout_->adjustSize();
    } catch (const std::exception& e) {
        readout_->setText(tr("Render failed: %1").arg(QString::fromUtf8(e.what())));
        readout_->adjustSize();
    }
}

QString PreviewWidget::readout() const { return readout_->text(); }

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
    } catch (const std::exception&) {
    }
    readout_->setText(text);
    readout_->adjustSize();
    placeCameraBadge();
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
        case Drag::None:
            break;
    }
}

void PreviewWidget::mouseReleaseEvent(QMouseEvent*) {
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
    switch (event->key()) {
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
    : QWidget(parent), preview_(new PreviewWidget(session, this)), toolBar_(new QToolBar(this)) {
    setObjectName(QStringLiteral("previewPanel"));
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(0);
    layout->addWidget(toolBar_);
    layout->addWidget(preview_, 1);

    toolBar_->addAction(tr("Frame"), preview_, &PreviewWidget::frameMesh)->setToolTip(tr("Frame the mesh (F)"));
    toolBar_->addAction(tr("Front"), preview_, &PreviewWidget::viewFront)->setToolTip(tr("Front view (1)"));
    toolBar_->addAction(tr("Side"), preview_, &PreviewWidget::viewSide)->setToolTip(tr("Side view (3)"));
    toolBar_->addAction(tr("Top"), preview_, &PreviewWidget::viewTop)->setToolTip(tr("Top view (7)"));
    toolBar_->addAction(tr("Scene cam"), preview_, &PreviewWidget::viewFromSceneCamera)
        ->setToolTip(tr("Look through the document's scene camera (0)"));
    toolBar_->addAction(tr("Set cam"), preview_, &PreviewWidget::setSceneCameraFromView)
        ->setToolTip(tr("Write this view into the document's scene camera (undoable; keys where the camera is animated)"));
    toolBar_->addAction(tr("Key cam"), preview_, &PreviewWidget::keyViewIntoShot)
        ->setToolTip(tr("Key this view into the shot camera at the current frame, so the bake sees what you see "
                        "(Ctrl+Alt+0, undoable)"));
    toolBar_->addSeparator();

    auto* view = new QComboBox(toolBar_);
    view->setObjectName(QStringLiteral("debugView"));
    for (const render::DebugView v : render::allDebugViews())
        view->addItem(QString::fromUtf8(render::debugViewName(v).data(), static_cast<qsizetype>(render::debugViewName(v).size())),
                      static_cast<int>(v));
    view->setToolTip(tr("Debug view: final, highlight only, diffuse only, true / pseudo / blended normals"));
    toolBar_->addWidget(view);
    connect(view, &QComboBox::activated, this, [this, view](int i) {
        preview_->settings().view = static_cast<render::DebugView>(view->itemData(i).toInt());
        preview_->update();
    });
    auto* lookup = new QComboBox(toolBar_);
    lookup->setObjectName(QStringLiteral("lookup"));
    lookup->addItem(tr("cube map"), static_cast<int>(render::HighlightLookup::CubeMap));
    lookup->addItem(tr("direct"), static_cast<int>(render::HighlightLookup::Direct));
    lookup->setToolTip(tr("Highlight lookup: through the cube map, or directly from the masks"));
    toolBar_->addWidget(lookup);
    connect(lookup, &QComboBox::activated, this, [this, lookup](int i) {
        preview_->settings().lookup = static_cast<render::HighlightLookup>(lookup->itemData(i).toInt());
        preview_->update();
    });
    connect(preview_, &PreviewWidget::contextReady, this, [this, lookup] {
        lookup->setCurrentIndex(lookup->findData(static_cast<int>(preview_->settings().lookup)));
    });
    auto* sphere = new QCheckBox(tr("Sphere"), toolBar_);
    sphere->setObjectName(QStringLiteral("showSphere"));
    sphere->setChecked(preview_->settings().guideSphere);
    sphere->setToolTip(tr("Show the guide sphere; drag its centre O to move it"));
    toolBar_->addWidget(sphere);
    connect(sphere, &QCheckBox::toggled, this, [this](bool on) {
        preview_->settings().guideSphere = on;
        preview_->update();
    });
    auto* follow = new QCheckBox(tr("Follows view"), toolBar_);
    follow->setObjectName(QStringLiteral("followView"));
    follow->setChecked(preview_->followsView());
    follow->setToolTip(tr("On: the highlight follows this view's camera. Off: the document's scene camera drives it."));
    toolBar_->addWidget(follow);
    connect(follow, &QCheckBox::toggled, preview_, &PreviewWidget::setFollowsView);
}

}  // namespace glint::ui
