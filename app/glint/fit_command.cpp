// glint fit: a highlight layer's α_v, α_l, β_v, β_l fitted from the poses saved in the
// preset (glint/graph/pose_fit.hpp; docs/cli.md, "glint fit"), the same fit as the
// Studio's Fit.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "glint/graph/bake_job.hpp"
#include "glint/graph/pose_fit.hpp"
#include "glint/graph/preset.hpp"

namespace fs = std::filesystem;

namespace glint::cli {

namespace {

std::string fixed(double x, int decimals = 4) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
    return buf;
}

std::string angle(double deg) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%7.1f°", deg);
    return buf;
}

nlohmann::json residualJson(const PoseResidual& r) {
    return {{"du", r.du}, {"dv", r.dv}, {"distance", r.distance}, {"reached", {r.reached.x, r.reached.y}}};
}

}  // namespace

void addFitCommand(CLI::App& app, FitArgs& a) {
    CLI::App* c = app.add_subcommand("fit", "Fit a highlight layer's alpha_view, alpha_light, beta_view, beta_light from its poses");
    c->add_option("preset", a.preset, "Preset file (JSON) with the layer's poses (saved by Glint Studio's Pose tool)")->required();
    c->add_option("--layer", a.layer, "The highlight node whose poses are fitted")->required();
    c->add_option("--write", a.write, "Write the preset with the fitted weights (static values) to this file (may be the preset)");
    c->add_flag("--point-weights", a.pointWeights, "Also fit the motion weights of the points the poses grab (the shape changes)");
    c->add_option("--hold", a.hold, "Keep these weights as they are: alpha_view, alpha_light, beta_view, beta_light (repeatable or comma-separated)")
        ->delimiter(',');
    c->add_option("--frame", a.frame, "The frame the weights are read at before the fit (default: the preset's frame)");
    c->add_flag("--json", a.json, "Print the result as one JSON object");
    c->add_option("--asset-path", a.assetPaths, "Folder besides the mesh's own that its files may be in (repeatable; docs/security.md)");
}

int runFit(const FitArgs& a) {
    FitOptions options;
    options.pointWeights = a.pointWeights;
    for (const std::string& h : a.hold) {
        bool known = false;
        for (std::size_t i = 0; i < kMotionWeightParams.size(); ++i)
            if (h == kMotionWeightParams[i]) {
                options.hold[i] = true;
                known = true;
            }
        if (!known) throw usage("--hold", "unknown weight '" + h + "' (known: alpha_view, alpha_light, beta_view, beta_light)");
    }
    const fs::path presetPath = a.preset;
    Document doc = loadPreset(presetPath);
    const AssetAccess assets = assetAccessFromFolders(a.assetPaths, "--asset-path");
    EvalContext ctx = presetContext(doc, presetPath, assets);
    if (a.frame) ctx.frame = *a.frame;
    // The fit's refusals name the layer's place; the file is the preset.
    const auto inPreset = [&](auto&& fn) {
        try {
            fn();
        } catch (const InputError& e) {
            std::vector<Diagnostic> all = e.diagnostics();
            for (Diagnostic& d : all)
                if (d.file.empty()) d.file = presetPath.string();
            throw InputError(std::move(all));
        }
    };
    PoseFit fit;
    inPreset([&] { fit = fitPoses(doc, a.layer, ctx, options); });

    if (a.json) {
        nlohmann::json j;
        j["layer"] = fit.layer;
        j["poses"] = fit.residuals.size();
        nlohmann::json before, after;
        for (std::size_t i = 0; i < 4; ++i) {
            before[kMotionWeightParams[i]] = fit.before[i];
            after[kMotionWeightParams[i]] = fit.weights[i];
        }
        j["before"] = before;
        j["weights"] = after;
        nlohmann::json poses = nlohmann::json::array();
        for (std::size_t i = 0; i < fit.residuals.size(); ++i)
            poses.push_back({{"before", residualJson(fit.residualsBefore[i])}, {"after", residualJson(fit.residuals[i])}});
        j["residuals"] = poses;
        j["rms_before"] = fit.rmsBefore;
        j["rms"] = fit.rms;
        nlohmann::json points = nlohmann::json::object();
        for (const auto& [id, w] : fit.pointWeights) points[std::to_string(id)] = w;
        if (options.pointWeights) j["point_weights"] = points;
        j["notes"] = fit.notes;
        std::cout << j.dump(2) << "\n";
    } else {
        std::ostringstream out;
        out << a.layer << ": " << fit.residuals.size() << " poses\n";
        out << "  weight        before   fitted\n";
        for (std::size_t i = 0; i < 4; ++i) {
            char line[128];
            std::snprintf(line, sizeof line, "  %-12s %7s  %7s%s\n", kMotionWeightParams[i], fixed(fit.before[i]).c_str(),
                          fixed(fit.weights[i]).c_str(), options.hold[i] ? "  (held)" : "");
            out << line;
        }
        for (const auto& [id, w] : fit.pointWeights) out << "  point " << id << " weight " << fixed(w) << "\n";
        out << "  pose  frame     view (az, el)       light (az, el)    residual before    after   (canvas units)\n";
        const std::vector<Pose>& poses = doc.findNode(a.layer)->poses;
        for (std::size_t i = 0; i < fit.residuals.size(); ++i) {
            const PoseResidual& r = fit.residuals[i];
            char line[256];
            std::snprintf(line, sizeof line, "  %4zu %6s  %s %s   %s %s   %15s  %7s\n", i + 1,
                          fixed(poses[i].frame, 1).c_str(), angle(r.viewAzimuth).c_str(), angle(r.viewElevation).c_str(),
                          angle(r.lightAzimuth).c_str(), angle(r.lightElevation).c_str(),
                          fixed(fit.residualsBefore[i].distance).c_str(), fixed(r.distance).c_str());
            out << line;
        }
        char line[128];
        std::snprintf(line, sizeof line, "  rms%*s%15s  %7s\n", 50, "", fixed(fit.rmsBefore).c_str(), fixed(fit.rms).c_str());
        out << line;
        for (const std::string& n : fit.notes) out << "  note: " << n << "\n";
        std::cout << out.str();
    }
    if (!a.write.empty()) {
        inPreset([&] { applyPoseFit(doc, fit); });
        prepareOutputFolder(a.write, "--write");
        keepMeshPath(doc, presetPath, a.write);
        savePreset(doc, a.write);
        if (!a.json) std::cout << "wrote " << a.write << "\n";
    }
    return kExitOk;
}

}  // namespace glint::cli
