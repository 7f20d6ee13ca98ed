#pragma once
// A bake of one frame or a sequence of a document to image files, as `glint bake` does it
// (docs/cli.md), for callers that hold the document in memory (Glint Studio's export
// dialog): the same evaluation, the same baker, layouts, write options and metadata, so
// the files are byte-identical to the CLI's for the same settings.
//
// Everything that can be wrong with the settings or the document is found before the
// first file is written (prepareBakeJob); runBakeJob then bakes the frames on worker
// threads and reports each finished frame. A cancel flag stops it between two images;
// finished images stay in place (each is written under a temporary name and renamed).

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "glint/bake/layout.hpp"
#include "glint/graph/document.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/io/asset_access.hpp"
#include "glint/io/image.hpp"

namespace glint {

// The settings of one bake; the fields mirror `glint bake`'s options (named in brackets,
// and in the `where` of the diagnostics).
struct BakeJob {
    int size = 256;                          // [--size] N, 1 .. 8192
    std::string out;                         // [--out] pattern with #### and {face}
    std::vector<int> frames;                 // [--frames] empty: the document's frame
    CubeLayout layout = CubeLayout::Faces;   // [--layout]
    std::optional<ImageFormat> format;       // [--format] absent: from --out's extension
    std::optional<SampleDepth> depth;        // [--depth] absent: the format's default
    std::optional<ColorEncoding> color;      // [--color] absent: the format's default
    std::optional<PngCompression> pngCompression;   // [--png-compression] every PNG file the job writes
    std::string latlong;                     // [--latlong] optional pattern
    std::string preview;                     // [--preview] optional pattern
    std::optional<glm::dvec3> eye;           // [--camera] model-local eye for every frame
    std::optional<glm::dvec3> lightPosition; // [--light]
    std::optional<glm::dvec3> lightDirection;// [--light-dir]
    std::string node;                        // [--node] guide_sphere to bake; empty: the output
    int maskHeight = 0;                      // [--mask-height] 0: 2N
    int threads = 0;                         // [--threads] 0: one per hardware thread
    // [--resume] skip frames whose files are all complete images of that frame (each is
    // decoded whole and its size and glint:frame checked); any other frame is baked again.
    bool resume = false;
    // [--scene] a glTF/GLB shot whose camera, light and head node replace the document's
    // scene tracks over the frames baked ([--scene-camera], [--scene-light], [--scene-node]).
    std::string scene, sceneCamera, sceneLight, sceneNode;
    // [--scene-frame-offset] the file's time t is frame t * fps + offset; absent: the
    // shot's first key is the document's first frame (setShotTiming, glint/graph/scene.hpp).
    std::optional<double> sceneFrameOffset;
    // The shot's start time when it is the character's own file (the character's clock,
    // glint/graph/character_rig.hpp): one timeline for both. Unset: the shot's own rule.
    std::optional<double> sceneStartTime;
    AssetAccess assets;                      // [--asset-path] more folders the shot's buffers may be in
};

// One file of a frame.
struct BakeJobFile {
    std::string path;
    std::optional<CubeFace> face;
    enum class Kind { Layout, LatLong, Preview } kind = Kind::Layout;
    int width = 0, height = 0;   // the image's size in pixels
};

// A checked job: the frames, and every file each frame writes.
struct PreparedBakeJob {
    BakeJob job;
    std::optional<Document> sceneDocument;   // the document with --scene applied, if given
    std::vector<int> frames;
    ImageWriteOptions layoutOptions;
    std::optional<ImageWriteOptions> latlongOptions, previewOptions;
    std::vector<std::vector<BakeJobFile>> files;   // per frame, in writing order
    std::vector<Diagnostic> warnings;              // from --scene: keys between frames, frames outside the shot
    std::size_t fileCount() const;
};

struct BakeJobProgress {
    int frame = 0;
    std::size_t finished = 0;   // frames done or skipped so far, this one included
    std::size_t count = 0;      // frames in the job
    bool skipped = false;       // --resume: the frame's files were all complete
    // --resume: files of this frame that existed but were not complete images of the
    // frame ("PATH: damaged: ..."), so the frame was baked again.
    std::vector<std::string> redone;
    std::vector<std::string> files;   // written for this frame
    double seconds = 0.0;
};

struct BakeJobResult {
    std::size_t baked = 0;
    std::size_t skipped = 0;
    bool cancelled = false;
    std::vector<std::string> files;   // every file written, in the order they finished
};

// Checks the settings and evaluates the document at every frame; creates the output
// folders and checks they are writable. Throws InputError naming the option (where =
// "--out", "--frames", ...) or the document's node and channel.
PreparedBakeJob prepareBakeJob(const Document& doc, const EvalContext& context, const BakeJob& job);

// Bakes a prepared job (of `doc`, or of its sceneDocument when --scene was given). `onFrame` is called from worker threads (one call at a time)
// after each frame. `cancel` (may be null) is polled before each image: when set, the
// workers stop and the result says cancelled. Throws RuntimeFailure when a write fails
// (images finished before stay).
BakeJobResult runBakeJob(const Document& doc, const EvalContext& context, const PreparedBakeJob& job,
                         const std::function<void(const BakeJobProgress&)>& onFrame = {},
                         const std::atomic<bool>* cancel = nullptr);

// Creates the folder of `file` if needed and checks that files can be made in it (root
// passes access() checks everywhere, so it really makes one). Throws InputError with
// where = `option`.
void prepareOutputFolder(const std::filesystem::path& file, const std::string& option);

// Hidden temporaries (".NAME.tmp-PID-N.ext") that a killed bake left in `folder`.
void removeStaleBakeTemporaries(const std::string& folder);

}  // namespace glint
