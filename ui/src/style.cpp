#include "glint/ui/style.hpp"

#include <array>

#include <QApplication>
#include <QPalette>
#include <QStyleFactory>

namespace glint::ui {

QColor layerColour(int index) {
    static const std::array<QColor, 6> colours{QColor(255, 166, 77), QColor(90, 200, 250), QColor(120, 220, 140),
                                               QColor(255, 120, 170), QColor(240, 215, 90), QColor(170, 150, 255)};
    const auto n = static_cast<int>(colours.size());
    return colours[static_cast<std::size_t>(((index % n) + n) % n)];
}

void applyStudioStyle(QApplication& app) {
    app.setStyle(QStyleFactory::create(QStringLiteral("Fusion")));
    QPalette p;
    const QColor window(45, 46, 52), base(32, 33, 38), text(220, 222, 228), highlight(232, 140, 60);
    p.setColor(QPalette::Window, window);
    p.setColor(QPalette::WindowText, text);
    p.setColor(QPalette::Base, base);
    p.setColor(QPalette::AlternateBase, window);
    p.setColor(QPalette::ToolTipBase, base);
    p.setColor(QPalette::ToolTipText, text);
    p.setColor(QPalette::Text, text);
    p.setColor(QPalette::Button, QColor(58, 60, 67));
    p.setColor(QPalette::ButtonText, text);
    p.setColor(QPalette::BrightText, Qt::white);
    p.setColor(QPalette::Highlight, highlight);
    p.setColor(QPalette::HighlightedText, Qt::black);
    p.setColor(QPalette::PlaceholderText, QColor(130, 132, 140));
    p.setColor(QPalette::Disabled, QPalette::Text, QColor(120, 122, 130));
    p.setColor(QPalette::Disabled, QPalette::ButtonText, QColor(120, 122, 130));
    p.setColor(QPalette::Disabled, QPalette::WindowText, QColor(120, 122, 130));
    app.setPalette(p);
}

}  // namespace glint::ui
