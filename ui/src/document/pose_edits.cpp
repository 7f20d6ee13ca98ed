// The Studio's pose edits and Fit (glint/ui/document/pose_edits.hpp).
#include "glint/ui/document/pose_edits.hpp"

#include <cmath>
#include <cstdio>

#include "glint/error.hpp"
#include "glint/math/angles.hpp"

namespace glint::ui {

namespace {

constexpr double kDegrees = 180.0 / kPi;

double angleDifference(double a, double b) { return std::fabs(std::remainder(a - b, kTwoPi)) * kDegrees; }

bool sameView(const Pose& a, const Pose& b, const glm::dvec3& origin) {
    if (a.frame != b.frame) return false;
    const Angles ea = anglesAround(a.eye, origin), eb = anglesAround(b.eye, origin);
    const Angles la = anglesOf(lightVector(a.light, origin)), lb = anglesOf(lightVector(b.light, origin));
    return angleDifference(ea.theta, eb.theta) < kSamePoseViewDegrees &&
           angleDifference(ea.thetaY, eb.thetaY) < kSamePoseViewDegrees &&
           angleDifference(la.theta, lb.theta) < kSamePoseViewDegrees &&
           angleDifference(la.thetaY, lb.thetaY) < kSamePoseViewDegrees;
}

const Node& layerNode(const DocumentSession& session, const std::string& layer) {
    const Node* n = session.document().findNode(layer);
    if (!n || n->type != node_types::kHighlight)
        throw InputError(Diagnostic{"", layer, "poses belong to highlight layers; '" + layer + "' is not one"});
    return *n;
}

}  // namespace

RecordedPose recordPose(DocumentSession& session, const std::string& layer, const Pose& pose) {
    const Node& node = layerNode(session, layer);
    if (!node.foreignPoses.empty())
        throw InputError(Diagnostic{"", layer + ".poses",
                                    "'" + layer + "' keeps poses a later Glint wrote (a format this one doesn't read): "
                                    "posing here would replace them; clear them first (Poses ▸ Clear) to pose anew"});
    glm::dvec3 origin(0.0);
    try {
        origin = session.displayed()->sphere.origin;
    } catch (const std::exception&) {
        origin = session.evalContext().defaultOrigin.value_or(glm::dvec3(0.0));
    }
    std::vector<Pose> poses = node.poses;
    RecordedPose r;
    for (std::size_t i = 0; i < poses.size() && !r.replaced; ++i)
        if (sameView(poses[i], pose, origin)) {
            poses[i] = pose;
            r.number = i + 1;
            r.replaced = true;
        }
    if (!r.replaced) {
        poses.push_back(pose);
        r.number = poses.size();
    }
    r.count = poses.size();
    session.edit(QStringLiteral("Pose %1 (%2)").arg(QString::fromStdString(layer)).arg(r.number),
                 [&](Document& d) { d.setPoses(layer, poses); });
    return r;
}

void removePose(DocumentSession& session, const std::string& layer, std::size_t index) {
    std::vector<Pose> poses = layerNode(session, layer).poses;
    if (index >= poses.size()) return;
    poses.erase(poses.begin() + static_cast<std::ptrdiff_t>(index));
    session.edit(QStringLiteral("Delete pose %1 of %2").arg(index + 1).arg(QString::fromStdString(layer)),
                 [&](Document& d) { d.setPoses(layer, poses); });
}

void clearPoses(DocumentSession& session, const std::string& layer) {
    layerNode(session, layer);
    session.edit(QStringLiteral("Clear poses of %1").arg(QString::fromStdString(layer)), [&](Document& d) {
        d.setPoses(layer, {});
        d.setForeignPoses(layer, {});
    });
}

PoseFit fitLayerToPoses(DocumentSession& session, const std::string& layer, const FitOptions& options, bool key) {
    const PoseFit fit = fitPoses(session.displayedDocument(), layer, session.evalContext(), options);
    std::vector<std::pair<std::string, double>> values;
    for (std::size_t i = 0; i < kMotionWeightParams.size(); ++i)
        if (!options.hold[i]) values.emplace_back(kMotionWeightParams[i], fit.weights[i]);
    for (const auto& [id, w] : fit.pointWeights) values.emplace_back(pointChannelName("shape", id, 2), w);
    const QString text = QStringLiteral("Fit %1 to %2 poses").arg(QString::fromStdString(layer)).arg(fit.residuals.size());
    if (key) {
        const double frame = std::round(session.currentFrame());
        session.edit(text + QStringLiteral(" (keyed)"), [&](Document& d) {
            for (const auto& [channel, value] : values) d.setKey(layer, channel, frame, value);
        });
    } else {
        session.setChannelsAtFrame(text, layer, values);
    }
    return fit;
}

std::string describeFit(const PoseFit& fit) {
    static const char* names[] = {"α_v", "α_l", "β_v", "β_l"};
    std::string out;
    char buf[160];
    for (std::size_t i = 0; i < 4; ++i) {
        std::snprintf(buf, sizeof buf, "%s%s %.3f → %.3f", i ? ", " : "", names[i], fit.before[i], fit.weights[i]);
        out += buf;
    }
    for (const auto& [id, w] : fit.pointWeights) {
        std::snprintf(buf, sizeof buf, ", point %u weight %.3f", id, w);
        out += buf;
    }
    std::snprintf(buf, sizeof buf, "; residual (rms) %.4f → %.4f canvas units over %zu poses", fit.rmsBefore, fit.rms,
                  fit.residuals.size());
    out += buf;
    for (const std::string& n : fit.notes) out += "\n• " + n;
    return out;
}

}  // namespace glint::ui
