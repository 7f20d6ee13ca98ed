#pragma once
// Pictures for people rather than pipelines: a baked lat-long image composited over a
// dark background with a faint guide grid, opaque, so that a warm-white highlight is
// visible in any image viewer (a transparent file shows as white on white in many).

#include "glint/bake/baker.hpp"

namespace glint {

// `latlong` is a lat-long bake in OpenEXR orientation (DirectionTable::latLong). The
// result is opaque: highlight + background * (1 - coverage), with grid lines every 45
// degrees and brighter lines on the equator and the front meridian (+Z).
RgbaImage latLongPreview(const RgbaImage& latlong);

}  // namespace glint
