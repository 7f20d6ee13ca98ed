#pragma once
// The Studio's edits of a layer's poses and the Fit (docs/studio.md, "Poses and Fit"),
// one place for the preview's Pose tool, the inspector's Poses section and the menus.
// Each is one undo step through the session; the fit itself is core's
// (glint/graph/pose_fit.hpp), the same as `glint fit`.

#include <cstddef>
#include <string>

#include "glint/graph/pose_fit.hpp"
#include "glint/ui/document/document_session.hpp"

namespace glint::ui {

// Two poses are from the same view when the view's and the light's angles around O
// differ by less than this (degrees) and they were posed at the same frame.
inline constexpr double kSamePoseViewDegrees = 0.5;

struct RecordedPose {
    std::size_t number = 0;   // 1-based, in the layer's list
    std::size_t count = 0;    // the layer's poses now
    bool replaced = false;    // it took the place of a pose from the same view
};

// Adds `pose` to the layer's poses (one undo step "Pose LAYER"), in place of a pose from
// the same view when there is one. Throws InputError (nothing changed) when the layer keeps
// poses of a later format (they would be lost), or the pose is refused.
RecordedPose recordPose(DocumentSession& session, const std::string& layer, const Pose& pose);

void removePose(DocumentSession& session, const std::string& layer, std::size_t index);
void clearPoses(DocumentSession& session, const std::string& layer);

// Fits the layer's weights from its poses at the session's current frame (the document
// as shown) and applies them by the key rule (DocumentSession::setChannelsAtFrame):
// static values set, a key at this frame moved, an animated value elsewhere left
// pending, nothing keyed; with `key`, every fitted value is keyed at the current frame.
// One undo step. Throws InputError (nothing changed) when the poses can't be fitted.
PoseFit fitLayerToPoses(DocumentSession& session, const std::string& layer, const FitOptions& options, bool key);

// "α_v 1.000 → 0.700, ...; residual (rms) 0.149 → 0.000 canvas units" and the notes.
std::string describeFit(const PoseFit& fit);

}  // namespace glint::ui
