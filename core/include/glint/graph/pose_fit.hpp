#pragma once
// Fit a highlight layer's motion weights α_v, α_l, β_v, β_l from its poses
// (glint/graph/pose.hpp; docs/studio.md, "Poses and Fit"; docs/conventions.md for step I).
//
// Step I is linear in the weights: at pose i, around O at the pose's frame,
//   du_i = (α_v θ(e_i) + α_l θ(l_i)) / 2π,   dv_i = clamp((β_v θy(e_i) + β_l θy(l_i)) / π, dv_min, dv_max)
// and the grabbed spot reaches F(anchor_i) + k_i (du_i, dv_i), F being the layer's
// operations at zero shift (they travel with the shift) and k_i the motion weight of the
// shape's point nearest the anchor (1 for most shapes). So du and dv separate into two
// bounded least-squares problems of two unknowns each, solved exactly (the box [0, 1]²
// by its KKT cases), weighted by the poses' weights:
//   u: du is known modulo one turn; each pose's turn is taken nearest the fitted du and
//      the fit repeated until the turns stay (a few passes);
//   v: a pose that asks for dv past dv_min / dv_max is fitted to the limit (and says so).
// Weights the poses can't tell apart (the light at the same angle from the view in every
// pose, or every pose at one elevation) are kept as near their current values as the
// poses allow, with a note; weights held by FitOptions::hold are not changed. A set of
// poses that is all one view (one camera and light around O), or fewer than two poses,
// is refused with why.
//
// With FitOptions::pointWeights the points the poses grab also get motion weights
// (the shape changes: each such point's weight scales its shift), alternating with the
// α/β solve until neither changes.

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>

#include "glint/graph/document.hpp"
#include "glint/graph/evaluate.hpp"

namespace glint {

// α_v, α_l, β_v, β_l in this order, with the parameter names of a highlight.
inline constexpr std::array<const char*, 4> kMotionWeightParams = {"alpha_view", "alpha_light", "beta_view", "beta_light"};

struct FitOptions {
    bool pointWeights = false;
    std::array<bool, 4> hold{};   // keep α_v, α_l, β_v, β_l at the layer's values
};

struct PoseResidual {
    glm::dvec2 reached{0.0};   // where the grabbed spot is with the weights (u within half a turn of target)
    glm::dvec2 target{0.0};
    double du = 0.0, dv = 0.0;   // reached - target, canvas units (u wrapped into [-0.5, 0.5))
    double distance = 0.0;       // |(du, dv)|
    // The pose's view and light around O, degrees (for listing poses).
    double viewAzimuth = 0.0, viewElevation = 0.0, lightAzimuth = 0.0, lightElevation = 0.0;
};

struct PoseFit {
    std::string layer;
    std::array<double, 4> before{}, weights{};   // α_v, α_l, β_v, β_l
    std::vector<PoseResidual> residualsBefore, residuals;
    double rmsBefore = 0.0, rms = 0.0;           // RMS of the distances, by the poses' weights
    std::map<std::uint32_t, double> pointWeights;   // point id -> fitted motion weight
    std::vector<std::string> notes;              // what the poses could not decide, and what was kept
};

// Each pose of the layer evaluated with the layer's weights as they are (at the pose's
// frame). Throws InputError when the layer is not a highlight on the output's guide
// sphere or the document does not evaluate at a pose's frame.
std::vector<PoseResidual> poseResiduals(const Document& doc, std::string_view layer, const EvalContext& ctx);

// Throws InputError (where = "<layer>.poses") for a refused set, saying why.
PoseFit fitPoses(const Document& doc, std::string_view layer, const EvalContext& ctx, const FitOptions& options = {});

// The fit written into `doc` as static values: the four weights and, with point weights,
// the shape's points. Throws InputError, changing nothing, where a value it would set is
// animated (a curve can't take one value: key it in the Studio or remove the curve).
void applyPoseFit(Document& doc, const PoseFit& fit);

}  // namespace glint
