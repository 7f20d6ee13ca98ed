// glint — the headless command-line tool: bake cube maps from presets, validate
// presets, list node types. Exit codes: 0 ok, 1 runtime failure, 2 bad usage or input.
#include <cstdio>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "glint/error.hpp"

int main(int argc, char** argv) {
    CLI::App app{"Glint: parametric stylized highlights for character animation.\n"
                 "Bakes the guide sphere's cube map from a preset (see docs/cli.md)."};
    app.name("glint");
    app.set_version_flag("--version", std::string("glint ") + GLINT_VERSION);
    app.require_subcommand(1);
    app.fallthrough(false);

    glint::cli::BakeArgs bake;
    glint::cli::ValidateArgs validate;
    glint::cli::NodesArgs nodes;
    glint::cli::ImportSceneArgs importScene;
    glint::cli::RenderArgs render;
    glint::cli::FarmArgs farm;
    glint::cli::ExportArgs exportArgs;
    glint::cli::FitArgs fit;
    glint::cli::addBakeCommand(app, bake);
    glint::cli::addValidateCommand(app, validate);
    glint::cli::addNodesCommand(app, nodes);
    glint::cli::addImportSceneCommand(app, importScene);
    glint::cli::addRenderCommand(app, render);
    glint::cli::addFarmCommand(app, farm);
    glint::cli::addExportCommand(app, exportArgs);
    glint::cli::addFitCommand(app, fit);

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return app.exit(e);   // --help, --version
        std::cerr << "glint: " << e.what() << "\n";
        std::cerr << "Run 'glint --help' or 'glint COMMAND --help' for usage.\n";
        return glint::cli::kExitUsage;
    }

    try {
        if (app.got_subcommand("bake")) return glint::cli::runBake(bake);
        if (app.got_subcommand("validate")) return glint::cli::runValidate(validate);
        if (app.got_subcommand("nodes")) return glint::cli::runNodes(nodes);
        if (app.got_subcommand("import-scene")) return glint::cli::runImportScene(importScene);
        if (app.got_subcommand("render")) return glint::cli::runRender(render);
        if (app.got_subcommand("farm")) return glint::cli::runFarm(farm);
        if (app.got_subcommand("export")) return glint::cli::runExport(exportArgs);
        if (app.got_subcommand("fit")) return glint::cli::runFit(fit);
    } catch (const glint::InputError& e) {
        for (const auto& d : e.diagnostics()) std::cerr << "glint: " << d.format() << "\n";
        return glint::cli::kExitUsage;
    } catch (const glint::cli::Interrupted& e) {
        std::cerr << "glint: " << e.what() << "\n";
        return glint::cli::kExitFailure;
    } catch (const glint::RuntimeFailure& e) {
        std::cerr << "glint: " << e.what() << "\n";
        return glint::cli::kExitFailure;
    } catch (const std::exception& e) {
        std::cerr << "glint: internal error: " << e.what() << "\n";
        return glint::cli::kExitFailure;
    }
    return glint::cli::kExitUsage;
}
