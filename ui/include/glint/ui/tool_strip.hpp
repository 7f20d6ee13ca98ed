#pragma once
// A tool bar that wraps: its buttons and fields flow onto more rows where the panel is
// too narrow for one, instead of hiding behind an overflow chevron (whose menu lists no
// combo boxes or check boxes). The Studio's panels use it so that every control stays
// reachable in a small window (docs/studio.md, "Panels").

#include <vector>

#include <QLayout>
#include <QWidget>

class QAction;
class QToolButton;

namespace glint::ui {

// Lays its items out left to right, wrapping to a new row when the next one doesn't fit.
class FlowLayout : public QLayout {
public:
    explicit FlowLayout(QWidget* parent = nullptr, int spacing = 2);
    ~FlowLayout() override;

    void addItem(QLayoutItem* item) override;
    int count() const override;
    QLayoutItem* itemAt(int index) const override;
    QLayoutItem* takeAt(int index) override;
    Qt::Orientations expandingDirections() const override { return {}; }
    bool hasHeightForWidth() const override { return true; }
    int heightForWidth(int width) const override;
    QSize sizeHint() const override;
    QSize minimumSize() const override;
    void setGeometry(const QRect& rect) override;

private:
    int place(const QRect& rect, bool apply) const;
    std::vector<QLayoutItem*> items_;
    int gap_;
};

class ToolStrip : public QWidget {
    Q_OBJECT
public:
    explicit ToolStrip(QWidget* parent = nullptr);
    // A flat tool button for the action (its text, tool tip, checkable state).
    QToolButton* addAction(QAction* action);
    // A new action with this text, added as a button.
    QAction* addAction(const QString& text);
    void addWidget(QWidget* widget);
    void addSeparator();
    // The rows the items take at the current width.
    int rowCount() const;
};

}  // namespace glint::ui
