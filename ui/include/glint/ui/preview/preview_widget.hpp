#pragma once
// The 3D preview: the mesh shaded by glint::render::Renderer (core/render) in a
// QOpenGLWidget, which supplies the context (OpenGL 4.1 core) and the framebuffer.
//
// Navigation (docs/studio.md): Blender style by default — middle or left drag orbits,
// Shift+drag pans, Ctrl+drag or the wheel zooms; Maya style in the preferences — Alt+left
// orbits, Alt+middle pans, Alt+right or the wheel zooms. F frames the mesh; front, side
// and top views. With the guide sphere shown, its centre O is drawn as a handle that a
// left drag moves (in the plane facing the view), one undo step per drag.
//
// "Highlight follows view" (default on): the preview's eye drives du, dv (the session's
// view eye), so orbiting shows the highlight following the camera; off: the document's
// scene camera drives them and the view is only a look around. A badge at the top right
// says which camera drives the highlight and, when the view does and the shot camera would
// put it elsewhere (what a bake uses), says so in orange; Key View into Shot keys the view
// into the scene camera at the current frame (like Blender's "lock camera to view").

#include <chrono>
#include <memory>
#include <optional>

#include <QImage>
#include <QOpenGLWidget>
#include <QString>

#include <glm/vec3.hpp>

#include "glint/graph/evaluate.hpp"
#include "glint/render/renderer.hpp"

class QLabel;
class QToolBar;
class QComboBox;

namespace glint::ui {

class DocumentSession;
class LightWidget;

enum class NavigationStyle { Blender, Maya };

class PreviewWidget : public QOpenGLWidget {
    Q_OBJECT
public:
    explicit PreviewWidget(DocumentSession* session, QWidget* parent = nullptr);
    ~PreviewWidget() override;

    render::RenderSettings& settings() { return settings_; }
    void setSettings(const render::RenderSettings& s);
    NavigationStyle navigationStyle() const { return nav_; }
    void setNavigationStyle(NavigationStyle style) { nav_ = style; }
    bool followsView() const { return followView_; }
    void setFollowsView(bool on);

    // The orbit camera: angles in degrees, around `target`.
    struct Orbit {
        glm::dvec3 target{0.0, 1.0, 0.0};
        double azimuth = 0.0;
        double elevation = 10.0;
        double distance = 5.0;
        double fovY = 30.0;
    };
    const Orbit& orbit() const { return orbit_; }
    void setOrbit(const Orbit& orbit);
    render::ViewCamera viewCamera() const;

    void frameMesh();
    void viewFront();
    void viewSide();
    void viewTop();
    void viewFromSceneCamera();
    // Keeps the framing and looks at O from the shot camera's direction (the first view).
    void viewShotDirection();
    // Writes the view's eye and target into the document's scene camera at the current
    // frame (undoable): static values, keys where the camera is animated.
    void setSceneCameraFromView();
    // Keys the view into the shot camera at the current frame (undoable; View ▸ Key View
    // into Shot): afterwards the bake sees the highlight the preview shows at this frame.
    void keyViewIntoShot();
    // Which camera drives the highlight, as the badge over the view says it: "view",
    // "view=shot" (the view drives it and agrees with the shot camera) or "shot".
    QString drivingCamera() const;
    QString cameraBadgeText() const;

    bool hasRenderer() const { return renderer_ != nullptr; }
    QString rendererError() const { return error_; }
    QString contextDescription() const { return contextInfo_; }
    double lastFrameMilliseconds() const { return lastFrameMs_; }
    // The cheaper frame while a drag is in progress (DocumentSession::interactionActive):
    // direct lookup, masks DocumentSession::kCanvasMaskHeight high, the UV canvas's
    // resolution. On by default.
    bool draftWhileDragging() const { return draftWhileDragging_; }
    void setDraftWhileDragging(bool on) { draftWhileDragging_ = on; }
    bool lastFrameWasDraft() const { return lastFrameDraft_; }
    // The read-out shown over the view (angles, du, dv).
    QString readout() const;
    // The widget position of the guide-sphere centre O (absent: not on screen / no renderer).
    std::optional<QPointF> originOnScreen() const;
    LightWidget* lightWidget() const { return light_; }

signals:
    void frameRendered(double milliseconds);
    void contextReady(const QString& description);
    void statusMessage(const QString& text);

protected:
    void initializeGL() override;
    void paintGL() override;
    void resizeGL(int w, int h) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;

private:
    enum class Drag { None, Orbit, Pan, Zoom, Origin };
    void cameraChanged();
    // Something the frame shows changed: the overlays now, the frame at the next pass.
    void changed();
    void refreshOverlays();
    void placeCameraBadge();
    bool draftFrame() const;   // the frame to draw now is a draft
    void releaseRenderer();
    // From the evaluation the frame was drawn with (no second evaluation per paint).
    void updateReadout(const Evaluated& ev);
    void updateCameraBadge(const Evaluated& ev);
    void writeViewIntoShot(bool key);
    glm::dvec3 currentOrigin() const;

    DocumentSession* session_;
    std::unique_ptr<render::Renderer> renderer_;
    render::RenderSettings settings_;
    Orbit orbit_;
    NavigationStyle nav_ = NavigationStyle::Blender;
    bool followView_ = true;
    bool meshDirty_ = true;
    bool framedOnce_ = false;
    QString error_;
    QString contextInfo_;
    double lastFrameMs_ = 0.0;
    bool draftWhileDragging_ = true;
    bool lastFrameDraft_ = false;
    QString badgeState_;   // what the camera badge was last set for

    Drag drag_ = Drag::None;
    QPointF last_;
    std::uint64_t interaction_ = 0;
    glm::dvec3 dragOriginStart_{0.0};
    QPointF dragPressPos_;

    QLabel* readout_ = nullptr;
    QLabel* cameraBadge_ = nullptr;
    LightWidget* light_ = nullptr;
};

// The preview with its tool bar (views, debug view, lookup, guide sphere, follow view).
class PreviewPanel : public QWidget {
    Q_OBJECT
public:
    explicit PreviewPanel(DocumentSession* session, QWidget* parent = nullptr);
    PreviewWidget* preview() const { return preview_; }

private:
    PreviewWidget* preview_;
    QToolBar* toolBar_;
};

}  // namespace glint::ui
