#pragma once
// The Studio's look: a dark palette like other DCC tools, and the colours of the layers.

#include <QColor>

class QApplication;

namespace glint::ui {

// The colour that identifies highlight layer `index` in the canvas and the layer picker.
QColor layerColour(int index);

// Fusion style with a dark palette.
void applyStudioStyle(QApplication& app);

}  // namespace glint::ui
