#pragma once
// The inspector's Poses section for a highlight layer (docs/studio.md, "Poses and Fit"):
// its poses (view and light angles around O, the frame, the residual with the layer's
// weights now, in canvas units), View (look from a pose's eye), Delete, Clear, and Fit
// with its options (point weights, key at this frame) and the last fit's report.

#include <string>

#include <QWidget>

class QCheckBox;
class QLabel;
class QPushButton;
class QTableWidget;

namespace glint::ui {

class DocumentSession;

class PosePanel : public QWidget {
    Q_OBJECT
public:
    PosePanel(DocumentSession* session, std::string layer, QWidget* parent = nullptr);

    // Runs Fit as the button does; false (with the reason in the status) when refused.
    bool fit();
    QTableWidget* table() const { return table_; }

signals:
    void statusMessage(const QString& text);

private:
    void refresh();

    DocumentSession* session_;
    std::string layer_;
    QLabel* summary_;
    QTableWidget* table_;
    QCheckBox* pointWeights_;
    QCheckBox* key_;
    QPushButton* fit_;
    QPushButton* view_;
    QPushButton* remove_;
    QPushButton* clear_;
    QLabel* report_;
};

// Fit for the session's current layer, with the report kept for the inspector; the text
// for the status bar. One place for the inspector's button, the preview's Fit and the menu.
QString fitCurrentLayer(DocumentSession& session, bool pointWeights, bool key, bool* ok = nullptr);

}  // namespace glint::ui
