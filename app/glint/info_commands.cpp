// glint validate and glint nodes.
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "glint/graph/node_type.hpp"
#include "glint/graph/preset.hpp"

namespace glint::cli {

void addValidateCommand(CLI::App& app, ValidateArgs& a) {
    CLI::App* c = app.add_subcommand("validate", "Check presets and print every problem found");
    c->add_option("presets", a.presets, "Preset files (JSON)")->required();
}

int runValidate(const ValidateArgs& a) {
    int bad = 0;
    for (const std::string& p : a.presets) {
        const std::vector<Diagnostic> problems = validatePreset(p);
        if (problems.empty()) {
            const Document doc = loadPreset(p);
            std::size_t layers = 0;
            for (const Node& n : doc.nodes()) layers += n.type == node_types::kHighlight;
            std::cout << p << ": ok (" << doc.nodes().size() << " nodes, " << layers << " highlight layer"
                      << (layers == 1 ? "" : "s") << ")\n";
            continue;
        }
        ++bad;
        for (const Diagnostic& d : problems) std::cerr << d.format() << "\n";
        const std::size_t n = problemCount(problems);
        std::cerr << p << ": " << n << " problem" << (n == 1 ? "" : "s") << "\n";
    }
    return bad == 0 ? kExitOk : kExitUsage;
}

void addNodesCommand(CLI::App& app, NodesArgs& a) {
    CLI::App* c = app.add_subcommand("nodes", "List the node types a preset can use, with ports and parameters");
    c->add_flag("--json", a.json, "Machine-readable output");
}

int runNodes(const NodesArgs& a) {
    const NodeTypeRegistry& reg = builtinNodeTypes();
    if (a.json) {
        nlohmann::json out = nlohmann::json::array();
        for (const NodeType& t : reg.types()) {
            nlohmann::json j{{"type", t.name}, {"name", t.displayName}, {"category", t.category},
                             {"description", t.description}};
            for (const auto* ports : {&t.inputs, &t.outputs}) {
                nlohmann::json pj = nlohmann::json::array();
                for (const PortSpec& p : *ports)
                    pj.push_back({{"name", p.name}, {"type", portTypeName(p.type)}, {"multi", p.multi}});
                j[ports == &t.inputs ? "inputs" : "outputs"] = pj;
            }
            nlohmann::json params = nlohmann::json::array();
            for (const ParamSpec& p : t.params) {
                nlohmann::json pj{{"name", p.name}, {"kind", paramKindName(p.kind)}, {"description", p.description}};
                if (p.defaultValue) pj["default"] = formatParamValue(*p.defaultValue);
                if (p.min) pj["min"] = *p.min;
                if (p.max) pj["max"] = *p.max;
                if (!p.choices.empty()) pj["choices"] = p.choices;
                if (!p.displayName.empty()) pj["display_name"] = p.displayName;
                if (p.uiMin) pj["ui_min"] = *p.uiMin;
                if (p.uiMax) pj["ui_max"] = *p.uiMax;
                if (!p.unit.empty()) pj["unit"] = p.unit;
                params.push_back(pj);
            }
            j["params"] = params;
            out.push_back(j);
        }
        std::cout << out.dump(2) << "\n";
        return kExitOk;
    }
    for (const NodeType& t : reg.types()) {
        std::cout << t.name << "  (" << t.category << ") " << t.description << "\n";
        for (const PortSpec& p : t.inputs)
            std::cout << "    in  " << p.name << ": " << portTypeName(p.type) << (p.multi ? " (several)" : "") << "\n";
        for (const PortSpec& p : t.outputs) std::cout << "    out " << p.name << ": " << portTypeName(p.type) << "\n";
        for (const ParamSpec& p : t.params) {
            std::cout << "    " << p.name << " (" << paramKindName(p.kind);
            if (p.defaultValue) std::cout << ", default " << formatParamValue(*p.defaultValue);
            if (p.min || p.max)
                std::cout << ", range [" << (p.min ? formatNumber(*p.min) : "-inf") << ", "
                          << (p.max ? formatNumber(*p.max) : "inf") << "]";
            if (!p.unit.empty()) std::cout << ", " << p.unit;
            if (!p.choices.empty()) {
                std::cout << ", one of";
                for (const auto& ch : p.choices) std::cout << " " << ch;
            }
            std::cout << ") " << p.description << "\n";
        }
    }
    return kExitOk;
}

}  // namespace glint::cli
