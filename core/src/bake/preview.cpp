#include "glint/bake/preview.hpp"

#include <cmath>

namespace glint {

RgbaImage latLongPreview(const RgbaImage& lat) {
    RgbaImage out = lat;
    const int w = lat.width, h = lat.height;
    const double wd = w > 1 ? w - 1.0 : 1.0, hd = h > 1 ? h - 1.0 : 1.0;
    // A pixel is on a grid line when a multiple of 45 degrees falls inside it.
    const auto onLine = [](double a0, double a1, double step) { return std::floor(a0 / step) != std::floor(a1 / step); };
    for (int y = 0; y < h; ++y) {
        const double lat0 = 180.0 * (0.5 - (y - 0.5) / hd), lat1 = 180.0 * (0.5 - (y + 0.5) / hd);
        const bool equator = (lat0 >= 0.0) != (lat1 >= 0.0);
        const bool parallel = onLine(lat1, lat0, 45.0);
        for (int x = 0; x < w; ++x) {
            const double lon0 = 360.0 * (0.5 - (x - 0.5) / wd), lon1 = 360.0 * (0.5 - (x + 0.5) / wd);
            const bool front = (lon0 >= 0.0) != (lon1 >= 0.0);
            const bool meridian = onLine(lon1, lon0, 45.0);
            float bg[3] = {0.035f, 0.037f, 0.045f};
            if (parallel || meridian) bg[0] = bg[1] = bg[2] = 0.07f;
            if (equator || front) bg[0] = bg[1] = bg[2] = 0.16f;
            float* p = &out.rgba[(static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)) * 4];
            const float a = p[3] > 1.0f ? 1.0f : p[3];
            for (int c = 0; c < 3; ++c) p[c] += bg[c] * (1.0f - a);
            p[3] = 1.0f;
        }
    }
    return out;
}

}  // namespace glint
