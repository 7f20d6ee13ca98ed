// The UV canvas's backdrop: the texture space's fills, grid and labels drawn once per view,
// and the layers' mask images from the session's MaskStore (glint/ui/canvas/uv_canvas.hpp).
#include "glint/ui/canvas/uv_canvas.hpp"

#include <algorithm>
#include <cmath>

#include <QPainter>

#include "glint/ui/document/document_session.hpp"

#include "canvas/uv_canvas_internal.hpp"

namespace glint::ui {

using namespace canvas_detail;

const UvCanvas::MaskCache& UvCanvas::maskImage(const QString& id, const Shape& shape, double softness,
                                               const QColor& colour) const {
    // From the session's store: the preview's draft frame samples the same masks.
    const MaskStore::Held held = session_->maskStore()->get(shape, softness, DocumentSession::kCanvasMaskHeight);
    MaskCache& c = masks_[id];
    if (c.revision == held.revision && c.colour == colour.rgba() && !c.image.isNull()) return c;
    c.revision = held.revision;
    c.colour = colour.rgba();
    const MaskRaster& m = *held.mask;
    c.rowBegin = m.rowBegin;
    c.rows = m.empty() ? 0 : m.rowCount;
    if (c.rows == 0) {
        c.image = QImage(1, 1, QImage::Format_ARGB32_Premultiplied);
        c.image.fill(Qt::transparent);
        return c;
    }
    QImage img(m.width, m.rowCount, QImage::Format_ARGB32_Premultiplied);
    for (int r = 0; r < m.rowCount; ++r) {
        auto* line = reinterpret_cast<QRgb*>(img.scanLine(m.rowCount - 1 - r));   // v up
        for (int x = 0; x < m.width; ++x) {
            const float a = m.values[static_cast<std::size_t>(r) * static_cast<std::size_t>(m.width) + static_cast<std::size_t>(x)];
            const int alpha = static_cast<int>(std::lround(std::clamp(a, 0.0f, 1.0f) * 140.0f));
            line[x] = qPremultiply(qRgba(colour.red(), colour.green(), colour.blue(), alpha));
        }
    }
    c.image = std::move(img);
    return c;
}

void UvCanvas::updateBackdrop() const {
    const qreal dpr = devicePixelRatioF();
    if (backdrop_.size == size() && backdrop_.dpr == dpr && backdrop_.scale == scale_ && backdrop_.origin == origin_ &&
        backdrop_.snap == snap_ && backdrop_.font == font() && !backdrop_.under.isNull())
        return;
    backdrop_.size = size();
    backdrop_.dpr = dpr;
    backdrop_.scale = scale_;
    backdrop_.origin = origin_;
    backdrop_.snap = snap_;
    backdrop_.font = font();
    const QSize pixels(std::max(1, static_cast<int>(std::lround(width() * dpr))),
                       std::max(1, static_cast<int>(std::lround(height() * dpr))));
    backdrop_.under = QImage(pixels, QImage::Format_ARGB32_Premultiplied);
    backdrop_.under.setDevicePixelRatio(dpr);
    {
        QPainter p(&backdrop_.under);
        p.setRenderHint(QPainter::Antialiasing);
        p.fillRect(rect(), QColor(24, 25, 29));
        // The sphere's texture space and its wrapped copies on either side.
        p.fillRect(uvRect(-1.0, 0.0, 0.0, 1.0), QColor(33, 34, 40));
        p.fillRect(uvRect(1.0, 0.0, 2.0, 1.0), QColor(33, 34, 40));
        p.fillRect(uvRect(0.0, 0.0, 1.0, 1.0), QColor(42, 44, 52));
    }
    backdrop_.over = QImage(pixels, QImage::Format_ARGB32_Premultiplied);
    backdrop_.over.setDevicePixelRatio(dpr);
    backdrop_.over.fill(Qt::transparent);
    QPainter p(&backdrop_.over);
    p.setRenderHint(QPainter::Antialiasing);
    // Grid.
    const QRectF sphereRect = uvRect(0.0, 0.0, 1.0, 1.0);
    if (snap_ && kGridV * scale_ >= 6.0) {
        p.setPen(QPen(QColor(255, 255, 255, 14), 1.0));
        for (int i = 0; i <= 64; ++i) {
            const double x = toWidget({i * kGridU, 0.0}).x();
            p.drawLine(QPointF(x, sphereRect.top()), QPointF(x, sphereRect.bottom()));
        }
        for (int j = 0; j <= 32; ++j) {
            const double y = toWidget({0.0, j * kGridV}).y();
            p.drawLine(QPointF(sphereRect.left(), y), QPointF(sphereRect.right(), y));
        }
    }
    for (int i = -8; i <= 16; ++i) {   // every 45 degrees of longitude
        const double u = i / 8.0;
        const bool major = i % 4 == 0 || i % 4 == 2;
        p.setPen(QPen(QColor(255, 255, 255, i == 4 ? 70 : major ? 40 : 20), 1.0));
        const double x = toWidget({u, 0.0}).x();
        p.drawLine(QPointF(x, sphereRect.top()), QPointF(x, sphereRect.bottom()));
    }
    for (int j = 0; j <= 8; ++j) {   // every 22.5 degrees of latitude
        p.setPen(QPen(QColor(255, 255, 255, j == 4 ? 70 : j % 2 == 0 ? 36 : 18), 1.0));
        const double y = toWidget({0.0, j / 8.0}).y();
        p.drawLine(QPointF(toWidget({-1.0, 0.0}).x(), y), QPointF(toWidget({2.0, 0.0}).x(), y));
    }
    p.setPen(QPen(QColor(255, 255, 255, 110), 1.0));
    p.drawRect(sphereRect);

    // Labels.
    QFont f = font();
    f.setPointSizeF(std::max(7.0, f.pointSizeF() * 0.9));
    p.setFont(f);
    p.setPen(QColor(200, 205, 215, 170));
    const struct {
        double u;
        const char* text;
    } longitudes[] = {{0.0, "back  −Z"}, {0.25, "right  −X"}, {0.5, "front  +Z"}, {0.75, "left  +X"}, {1.0, "back  −Z"}};
    for (const auto& l : longitudes) {
        const QPointF at = toWidget({l.u, 1.0});
        p.drawText(QRectF(at.x() - 60, at.y() - 18, 120, 16), Qt::AlignCenter, QString::fromUtf8(l.text));
    }
    {
        const QPointF top = toWidget({0.0, 1.0});
        const QPointF bottom = toWidget({0.0, 0.0});
        p.drawText(QRectF(top.x() + 4, top.y() + 2, 120, 16), Qt::AlignLeft | Qt::AlignTop, tr("top  +Y"));
        p.drawText(QRectF(bottom.x() + 4, bottom.y() - 18, 120, 16), Qt::AlignLeft | Qt::AlignBottom, tr("bottom  −Y"));
        p.drawText(QRectF(toWidget({-1.0, 1.0}).x() + 4, top.y() + 2, 200, 16), Qt::AlignLeft | Qt::AlignTop,
                   tr("wrapped copy"));
        p.drawText(QRectF(toWidget({1.0, 1.0}).x() + 4, top.y() + 2, 200, 16), Qt::AlignLeft | Qt::AlignTop,
                   tr("wrapped copy"));
    }

}

}  // namespace glint::ui
