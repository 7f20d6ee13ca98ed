#pragma once
// The CPU reference bake of step II: C(d) = composition over the layers of
// M_layer(u(d) - du, v(d) - dv), written as premultiplied linear RGBA floats.
//
// Each layer's mask is rasterized from its shape. With all motion weights 1 the shape
// drawn at a frame is the drawn shape moved by (du, dv), so its mask is rasterized once
// and sampled shifted; with other weights the displaced shape c_i + w_i (du, dv) is
// rasterized for the frame and sampled unshifted. Masks are cached between frames while
// the shape, softness and resolution stay the same. A layer with operations (translate,
// rotate, scale, split, square: glint/bake/layer_ops.hpp, docs/operations.md) takes each
// texel's (u, v) back through them first and samples the same mask there.
//
// The work is split by tiles of output pixels, and every pixel is computed by one
// thread with the same operations in the same order: output is bit-identical whatever
// the thread count.

#include <cstddef>
#include <memory>
#include <vector>

#include <glm/vec4.hpp>

#include "glint/bake/direction_table.hpp"
#include "glint/bake/layer_ops.hpp"
#include "glint/bake/spec.hpp"
#include "glint/math/cube.hpp"
#include "glint/shape/mask.hpp"

namespace glint {

struct BakeOptions {
    int threads = 0;        // 0 = one per hardware thread
    int maskHeight = 0;     // mask raster H (W = 2H); 0 = twice the face size (or the image height)
};

// An RGBA float image: premultiplied, linear.
struct RgbaImage {
    int width = 0;
    int height = 0;
    std::vector<float> rgba;   // width * height * 4, rows from the top

    glm::vec4 pixel(int x, int y) const;
};

// The six faces of a cube map, each an N x N RgbaImage.
struct CubeMapImage {
    int size = 0;
    std::vector<float> rgba;   // 6 * N * N * 4: faces in OpenGL order, rows from the top

    glm::vec4 texel(CubeFace face, int column, int row) const;
    RgbaImage face(CubeFace face) const;
};

class Baker {
public:
    explicit Baker(BakeOptions options = {});
    ~Baker();
    Baker(const Baker&) = delete;
    Baker& operator=(const Baker&) = delete;

    CubeMapImage bakeCube(const SphereSpec& sphere, const SceneSpec& scene, int faceSize);
    RgbaImage bakeLatLong(const SphereSpec& sphere, const SceneSpec& scene, int width, int height);

    // Bakes into `out` (table->pixelCount() * 4 floats), cleared first.
    void bakeInto(const DirectionTable& table, int maskHeight, const SphereSpec& sphere,
                  const SceneSpec& scene, float* out);

    int threadCount() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

struct PreparedLayer;

// The value of one layer's mask at direction d for the given offset, evaluated the way
// the baker does (for tests and for the direct-lookup mode of the renderer). This form
// applies no operations: it is the layer as drawn, shifted.
float sampleLayer(const MaskRaster& mask, bool shifted, const glm::dvec2& uv, const Offset& offset);
// The same with the layer's operations (resolveOps, glint/bake/layer_ops.hpp): uv is taken
// back through them in float, as the baker does with its table's float (u, v), and the
// mask sampled there; 0 where uv comes from a split's gap. With no operations it is the
// form above exactly.
float sampleLayer(const MaskRaster& mask, bool shifted, const glm::dvec2& uv, const Offset& offset,
                  const std::vector<ResolvedOp>& ops);
// One prepared layer (glint/bake/layer_masks.hpp) at uv, with its operations.
float sampleLayer(const PreparedLayer& layer, const glm::dvec2& uv);

}  // namespace glint
