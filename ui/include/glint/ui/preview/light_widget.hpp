#pragma once
// A small light-direction control: a shaded ball seen from the front of the character
// (+Z towards the viewer, +Y up). The dot is where the light comes from; drag it (left
// button: the front half, right button or Shift: the back half). Point or directional.
// Edits the document's scene light, one undo step per drag.

#include <cstdint>

#include <QWidget>

#include <glm/vec3.hpp>

class QComboBox;

namespace glint::ui {

class DocumentSession;

class LightWidget : public QWidget {
    Q_OBJECT
public:
    explicit LightWidget(DocumentSession* session, QWidget* parent = nullptr);

    // The unit vector towards the light, model-local (from O for a point light).
    glm::dvec3 towardsLight() const;
    // Sets it (one undo step, or merged into `interaction`).
    void setTowardsLight(const glm::dvec3& towards, std::uint64_t interaction = 0);
    void setPointLight(bool point);
    // A smaller ball and a shorter light-kind list, for a small preview.
    void setCompact(bool compact);
    bool isCompact() const { return compact_; }

protected:
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;

private:
    void dragTo(const QPointF& p, bool back);
    QRectF ball() const;

    DocumentSession* session_;
    QComboBox* kind_;
    std::uint64_t interaction_ = 0;
    bool back_ = false;
    bool compact_ = false;
};

}  // namespace glint::ui
