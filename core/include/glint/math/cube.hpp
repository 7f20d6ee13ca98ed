#pragma once
// Cube-map faces in OpenGL order and orientation (DESIGN.md section 2).
// Face order +X, -X, +Y, -Y, +Z, -Z; file tokens px nx py ny pz nz.
// Within a face, column from s (left to right), row from t (top to bottom):
//   s = (sc/|ma| + 1)/2, t = (tc/|ma| + 1)/2, with sc, tc from the table below.
//   +X: sc=-z tc=-y   -X: sc=+z tc=-y   +Y: sc=+x tc=+z
//   -Y: sc=+x tc=-z   +Z: sc=+x tc=-y   -Z: sc=-x tc=-y

#include <array>
#include <optional>
#include <string_view>

#include <glm/vec3.hpp>

namespace glint {

enum class CubeFace : int { PX = 0, NX = 1, PY = 2, NY = 3, PZ = 4, NZ = 5 };
inline constexpr int kCubeFaceCount = 6;
inline constexpr std::array<CubeFace, 6> kCubeFaces{CubeFace::PX, CubeFace::NX, CubeFace::PY,
                                                    CubeFace::NY, CubeFace::PZ, CubeFace::NZ};

std::string_view faceToken(CubeFace face);                      // "px", "nx", ...
std::optional<CubeFace> faceFromToken(std::string_view token);

// A position on a face: s, t in [0, 1] (t grows downwards in the image).
struct FaceCoord {
    CubeFace face = CubeFace::PX;
    double s = 0.0;
    double t = 0.0;
};

// Which face a direction hits and where (ties between axes resolve in face order).
FaceCoord faceCoordOf(const glm::dvec3& d);

// Unit direction through face position (s, t).
glm::dvec3 directionOf(const FaceCoord& fc);

// Unit direction through the centre of texel (column, row) of an N x N face.
glm::dvec3 texelDirection(CubeFace face, int size, int column, int row);

// The texel of an N x N face that a direction falls in.
struct CubeTexel {
    CubeFace face = CubeFace::PX;
    int column = 0;
    int row = 0;
};
CubeTexel texelOf(const glm::dvec3& d, int size);

}  // namespace glint
