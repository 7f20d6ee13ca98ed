#include "glint/ui/animation/animation_panels.hpp"

#include <QDockWidget>

#include "glint/ui/animation/curve_editor.hpp"
#include "glint/ui/main_window.hpp"
#include "glint/ui/node_editor/node_editor.hpp"
#include "glint/ui/animation/timeline.hpp"

namespace glint::ui {

void addAnimationPanels(MainWindow& window) {
    DocumentSession& session = *window.session();
    auto* nodes = new NodeEditor(session, &window);
    auto* curves = new CurveEditor(session, &window);
    auto* timeline = new Timeline(session, &window);
    window.addPanel(nodes, QObject::tr("Node Editor"), QStringLiteral("nodeEditorDock"), Qt::BottomDockWidgetArea);
    window.addPanel(timeline, QObject::tr("Timeline"), QStringLiteral("timelineDock"), Qt::BottomDockWidgetArea);
    window.addPanel(curves, QObject::tr("Curve Editor"), QStringLiteral("curveEditorDock"), Qt::BottomDockWidgetArea);
    auto* nodeDock = window.findChild<QDockWidget*>(QStringLiteral("nodeEditorDock"));
    auto* timelineDock = window.findChild<QDockWidget*>(QStringLiteral("timelineDock"));
    auto* curveDock = window.findChild<QDockWidget*>(QStringLiteral("curveEditorDock"));
    if (!nodeDock || !timelineDock || !curveDock) return;
    // [node editor | curve editor] above the timeline, which spans the window.
    window.splitDockWidget(nodeDock, timelineDock, Qt::Vertical);
    window.splitDockWidget(nodeDock, curveDock, Qt::Horizontal);
    window.resizeDocks({nodeDock, timelineDock}, {300, 76}, Qt::Vertical);
    window.resizeDocks({nodeDock, curveDock}, {700, 700}, Qt::Horizontal);
}

}  // namespace glint::ui
