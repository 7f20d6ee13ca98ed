// A tool bar that wraps (glint/ui/tool_strip.hpp).
#include "glint/ui/tool_strip.hpp"

#include <algorithm>

#include <QAction>
#include <QFrame>
#include <QStyle>
#include <QToolButton>

namespace glint::ui {

FlowLayout::FlowLayout(QWidget* parent, int spacing) : QLayout(parent), gap_(spacing) {
    setContentsMargins(2, 1, 2, 1);
}

FlowLayout::~FlowLayout() {
    for (QLayoutItem* item : items_) delete item;
}

void FlowLayout::addItem(QLayoutItem* item) { items_.push_back(item); }
int FlowLayout::count() const { return static_cast<int>(items_.size()); }
QLayoutItem* FlowLayout::itemAt(int index) const {
    return index >= 0 && index < count() ? items_[static_cast<std::size_t>(index)] : nullptr;
}
QLayoutItem* FlowLayout::takeAt(int index) {
    if (index < 0 || index >= count()) return nullptr;
    QLayoutItem* item = items_[static_cast<std::size_t>(index)];
    items_.erase(items_.begin() + index);
    return item;
}

int FlowLayout::heightForWidth(int width) const { return place(QRect(0, 0, width, 0), false); }

QSize FlowLayout::sizeHint() const {
    // One row: as wide as everything side by side.
    int w = 0, h = 0;
    for (QLayoutItem* item : items_) {
        if (item->isEmpty()) continue;
        const QSize s = item->sizeHint();
        w += s.width() + gap_;
        h = std::max(h, s.height());
    }
    const QMargins m = contentsMargins();
    return {w + m.left() + m.right(), h + m.top() + m.bottom()};
}

QSize FlowLayout::minimumSize() const {
    // As narrow as the widest item: the rest wraps.
    QSize s;
    for (QLayoutItem* item : items_)
        if (!item->isEmpty()) s = s.expandedTo(item->minimumSize().expandedTo(item->sizeHint()));
    const QMargins m = contentsMargins();
    return s + QSize(m.left() + m.right(), m.top() + m.bottom());
}

void FlowLayout::setGeometry(const QRect& rect) {
    QLayout::setGeometry(rect);
    place(rect, true);
}

int FlowLayout::place(const QRect& rect, bool apply) const {
    const QMargins m = contentsMargins();
    const QRect area = rect.adjusted(m.left(), m.top(), -m.right(), -m.bottom());
    int x = area.x(), y = area.y(), rowHeight = 0;
    // Items of one row are centred vertically on it: place a row once it is complete.
    std::vector<std::pair<QLayoutItem*, int>> row;
    const auto flush = [&] {
        if (apply)
            for (const auto& [item, left] : row) {
                const QSize s = item->sizeHint();
                item->setGeometry(QRect(QPoint(left, y + (rowHeight - s.height()) / 2), s));
            }
        row.clear();
    };
    for (QLayoutItem* item : items_) {
        if (item->isEmpty()) continue;
        const QSize s = item->sizeHint();
        if (x + s.width() > area.right() + 1 && !row.empty()) {
            flush();
            x = area.x();
            y += rowHeight + gap_;
            rowHeight = 0;
        }
        row.emplace_back(item, x);
        x += s.width() + gap_;
        rowHeight = std::max(rowHeight, s.height());
    }
    flush();
    return y + rowHeight - rect.y() + m.bottom();
}

ToolStrip::ToolStrip(QWidget* parent) : QWidget(parent) {
    new FlowLayout(this);
    setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Preferred);
}

QToolButton* ToolStrip::addAction(QAction* action) {
    QWidget::addAction(action);
    auto* b = new QToolButton(this);
    b->setDefaultAction(action);
    b->setAutoRaise(true);
    b->setToolButtonStyle(Qt::ToolButtonTextOnly);
    layout()->addWidget(b);
    return b;
}

QAction* ToolStrip::addAction(const QString& text) {
    auto* a = new QAction(text, this);
    addAction(a);
    return a;
}

void ToolStrip::addWidget(QWidget* widget) {
    widget->setParent(this);
    layout()->addWidget(widget);
}

void ToolStrip::addSeparator() {
    auto* line = new QFrame(this);
    line->setFrameShape(QFrame::VLine);
    line->setFrameShadow(QFrame::Sunken);
    line->setFixedWidth(6);
    line->setMinimumHeight(18);
    layout()->addWidget(line);
}

int ToolStrip::rowCount() const {
    // A row starts where an item lies left of the one before it.
    int rows = 0, lastX = 1 << 30;
    for (int i = 0; i < layout()->count(); ++i) {
        const QLayoutItem* item = layout()->itemAt(i);
        if (item->isEmpty()) continue;
        const int x = item->geometry().x();
        if (x < lastX) ++rows;
        lastX = x;
    }
    return rows;
}

}  // namespace glint::ui
