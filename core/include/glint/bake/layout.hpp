#pragma once
// The ways a baked cube map is written to disk (DESIGN.md section 2, docs/layouts.md).
// A CubeMapImage holds N x N faces in OpenGL order and orientation (glint/math/cube.hpp);
// each layout arranges them as another tool expects:
//
//   faces     six N x N images, one per face (file token px nx py ny pz nz), OpenGL
//             orientation unchanged (three.js, game engines, glTexImage2D).
//   exr-cube  one N x 6N image, faces top to bottom +X -X +Y -Y +Z -Z, each in OpenEXR's
//             cube-face orientation: the OpenGL face mirrored left-right for +-X and +-Z,
//             top-bottom for +-Y (Imf::CubeMap); header envmap = cube.
//   hcross    4N x 3N:  row 0 [ .  +Y  .  .  ]   OpenGL orientation, empty cells
//                       row 1 [ -X +Z  +X -Z ]   transparent black (Unity, most
//                       row 2 [ .  -Y  .  .  ]   cube-map tools).
//   vcross    3N x 4N:  row 0 [ .  +Y  .  ]      OpenGL orientation except -Z, turned
//                       row 1 [ -X +Z  +X ]      180 degrees so that it joins -Y above it.
//                       row 2 [ .  -Y  .  ]
//                       row 3 [ .  -Z  .  ]
//   row       6N x N: +X -X +Y -Y +Z -Z left to right, OpenGL orientation (Unity's 6 x 1).
//   latlong   4N x 2N lat-long in OpenEXR's orientation, baked directly by
//             Baker::bakeLatLong (docs/conventions.md); header envmap = latlong.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "glint/bake/baker.hpp"
#include "glint/io/image.hpp"
#include "glint/math/cube.hpp"

namespace glint {

enum class CubeLayout { Faces, ExrCube, HCross, VCross, Row, LatLong };
inline constexpr std::array<CubeLayout, 6> kCubeLayouts{CubeLayout::Faces,  CubeLayout::ExrCube, CubeLayout::HCross,
                                                        CubeLayout::VCross, CubeLayout::Row,     CubeLayout::LatLong};

std::string_view layoutName(CubeLayout layout);   // "faces", "exr-cube", "hcross", "vcross", "row", "latlong"
std::optional<CubeLayout> layoutFromName(std::string_view name);
std::string layoutNameList();                      // "faces, exr-cube, hcross, vcross, row, latlong"

// Whether the layout writes one file per face (so the output pattern needs a face token).
bool layoutNeedsFaceToken(CubeLayout layout);

// The images a layout writes for N x N faces: how many, and the size of each.
struct LayoutSize {
    int images = 1;
    int width = 0;
    int height = 0;
};
LayoutSize layoutSize(CubeLayout layout, int faceSize);

// Extra header attributes to pass through ImageWriteOptions::attributes. For OpenEXR:
// exr-cube -> textureformat "CubeFace Environment" and latlong -> "LatLong Environment",
// which the EXR writer (core/src/io/exr_codec.cpp) also stores as the standard `envmap`
// attribute (cube / latlong), as OpenImageIO's did. Nothing for the other layouts or other formats.
std::vector<std::pair<std::string, std::string>> layoutAttributes(CubeLayout layout, ImageFormat format);

struct LayoutImage {
    std::optional<CubeFace> face;   // faces: the face this image is; otherwise empty
    RgbaImage image;
};

// The images of a layout, in writing order (faces: +X -X +Y -Y +Z -Z). Not for LatLong,
// which is baked rather than arranged: throws std::invalid_argument.
std::vector<LayoutImage> arrangeCube(CubeLayout layout, const CubeMapImage& cube);
// The same images from a cube map that is not needed afterwards: exr-cube takes over the
// cube's buffer (each face mirrored in place) and faces copies each face without zeroing
// a buffer first; the other layouts as above. `cube` is left empty for exr-cube.
std::vector<LayoutImage> arrangeCube(CubeLayout layout, CubeMapImage&& cube);

// The cube texel shown at pixel (x, y) of image `image` of a layout for N x N faces
// (the inverse of arrangeCube); empty for the unused cells of the crosses. Throws
// std::invalid_argument for LatLong or a pixel outside the image.
std::optional<CubeTexel> layoutSource(CubeLayout layout, int faceSize, int image, int x, int y);

}  // namespace glint
