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
//
// The Pose tool (P in the view, or the tool bar's Pose; docs/studio.md, "Poses and Fit"):
// a left drag on a highlight on the hair picks its layer (the lookup inverted:
// glint/render/highlight_pick.hpp) and moves it so that the grabbed spot stays under
// the cursor at this view and light (the session's pose drag); the release records a
// pose, one undo step. A drag that starts off the highlight orbits as usual. The current
// layer's poses are drawn on the hair where they were set, with their residuals.

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <QImage>
#include <QOpenGLWidget>
#include <QString>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "glint/graph/evaluate.hpp"
#include "glint/render/highlight_pick.hpp"
#include "glint/render/renderer.hpp"

class QAction;
class QLabel;
class QToolBar;
class QComboBox;

namespace glint::ui {

class DocumentSession;
class LightWidget;

enum class NavigationStyle { Blender, Maya };
enum class PreviewTool { Navigate, Pose };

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
    // The read-out over the view (angles, du, dv), all of it (a small view shows one line
    // of it and the rest in its tool tip).
    QString readout() const;
    // The widget position of the guide-sphere centre O (absent: not on screen / no renderer).
    std::optional<QPointF> originOnScreen() const;
    LightWidget* lightWidget() const { return light_; }

    PreviewTool tool() const { return tool_; }
    void setTool(PreviewTool tool);
    // The eye of the view that drives the highlight now (the view's when it follows the
    // view, else the shot camera's), model-local.
    glm::dvec3 drivingEye() const;
    // Orbits to look at O from `eye` (model-local): a pose's view.
    void lookFrom(const glm::dvec3& eye);
    // What is under the widget position: the surface, its canvas point and the highlight
    // layer there (absent: no renderer or nothing evaluates).
    std::optional<render::HighlightPick> pickAt(const QPointF& pos) const;
    // The widget position of a model-local point (absent: behind the camera or no renderer).
    std::optional<QPointF> project(const glm::dvec3& p) const;
    // The current layer's poses as drawn over the view.
    struct PoseMarker {
        std::size_t index = 0;   // in the layer's poses
        QPointF at;              // where its target is on the hair, on the widget
        bool hidden = false;     // behind the mesh from this view
        double residual = -1.0;  // canvas units with the layer's weights now (-1: not evaluated)
    };
    std::vector<PoseMarker> poseMarkers() const { return markers_; }
    // Below this size the overlays are compact (one-line read-out, short badge, small ball).
    static constexpr int kCompactWidth = 560;
    static constexpr int kCompactHeight = 420;
    bool compactOverlays() const { return compact_; }
    // The overlays' rectangles on the widget: read-out, camera badge, light ball.
    std::vector<QRect> overlayRects() const;

signals:
    void frameRendered(double milliseconds);
    void toolChanged(glint::ui::PreviewTool tool);
    void followsViewChanged(bool on);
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
    enum class Drag { None, Orbit, Pan, Zoom, Origin, Pose };
    render::Ray rayAt(const QPointF& pos) const;
    render::PickInputs pickInputs(const Evaluated& ev) const;
    void updatePoseDrag(const QPointF& pos);
    void finishPoseDrag(bool record);
    void updateMarkers();
    void paintMarkers();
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

    PreviewTool tool_ = PreviewTool::Navigate;
    bool compact_ = false;
    QString readoutText_;   // the whole read-out
    QString badgeText_;     // the badge's whole sentence
    // The Pose drag: the layer grabbed, the spot in its drawn shape, its shift and the
    // canvas point at the press, and where the cursor is on the canvas and the hair now.
    struct PoseGrab {
        std::string layer;
        glm::dvec2 anchor{0.0};
        glm::dvec2 pressUv{0.0};
        glm::dvec2 shift{0.0};
        glm::dvec2 targetUv{0.0};
        std::optional<glm::dvec3> surface;
        QPointF pressPos;
        bool moved = false;
    };
    std::optional<PoseGrab> grab_;
    mutable std::unique_ptr<LayerMaskCache> pickMasks_;   // on the session's store
    // The mesh the pick meets on a moving character: posed as the frame draws it (deformMesh,
    // the renderer's CPU reference), kept for the joint matrices and morph weights it was
    // posed with.
    struct PosedForPick {
        std::vector<glm::mat4> joints;
        std::vector<float> morphWeights;
        MeshData mesh;
    };
    mutable std::optional<PosedForPick> pickPosed_;
    std::vector<PoseMarker> markers_;
    // What the markers were placed for: the document, the view's size and its matrices (an
    // orbit with Follows view off, or a model transform animated over the frames, changes
    // no revision but moves every marker).
    struct MarkersFor {
        std::uint64_t revision = 0;
        int width = 0, height = 0;
        glm::dmat4 clip{1.0};   // projection * view (the model transform included)
        bool operator==(const MarkersFor& o) const {
            return revision == o.revision && width == o.width && height == o.height && clip == o.clip;
        }
    };
    std::optional<MarkersFor> markersFor_;

    QLabel* readout_ = nullptr;
    QLabel* cameraBadge_ = nullptr;
    LightWidget* light_ = nullptr;
};

// The preview with its tool bar (tools, views, debug view, lookup, guide sphere, follow
// view). The bar wraps onto more rows where the panel is too narrow for it, so every
// control stays reachable (docs/studio.md, "Small screens").
class PreviewPanel : public QWidget {
    Q_OBJECT
public:
    explicit PreviewPanel(DocumentSession* session, QWidget* parent = nullptr);
    PreviewWidget* preview() const { return preview_; }
    QWidget* toolBar() const { return toolBar_; }
    QAction* poseAction() const { return poseAction_; }
    QAction* fitAction() const { return fitAction_; }

signals:
    // Fit pressed in the tool bar (the main window runs it: glint/ui/document/pose_edits.hpp).
    void fitRequested();

private:
    PreviewWidget* preview_;
    QWidget* toolBar_;
    QAction* poseAction_ = nullptr;
    QAction* fitAction_ = nullptr;
};

}  // namespace glint::ui
