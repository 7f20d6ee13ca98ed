#pragma once
// The Studio's node editor, timeline and curve editor panels (issue 6), docked at the
// bottom of the main window: node editor and curve editor side by side, the timeline
// under both.

namespace glint::ui {

class MainWindow;

void addAnimationPanels(MainWindow& window);

}  // namespace glint::ui
