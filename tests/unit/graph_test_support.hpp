#pragma once
// Documents and registries shared by the graph, preset and animation tests.

#include <glm/vec3.hpp>

#include "glint/error.hpp"
#include "glint/graph/document.hpp"
#include "glint/graph/node_type.hpp"

namespace glint::test {

// The diagnostic of the InputError `fn` throws; "(no refusal)" when it throws none.
template <class F>
Diagnostic refusal(F&& fn) {
    try {
        fn();
    } catch (const InputError& e) {
        return e.diagnostics().front();
    }
    return {"", "", "(no refusal)"};
}

// highlight "a" -> guide_sphere "sphere" (centre (0, 1.5, 0)) -> toon_shading "shade".
inline Document chainDocument() {
    Document d;
    d.addNode("a", "highlight");
    d.addNode("sphere", "guide_sphere");
    d.addNode("shade", "toon_shading");
    d.connect({"a", "layer", "sphere", "layers"});
    d.connect({"sphere", "cubemap", "shade", "environment"});
    d.setParam("sphere", "center", glm::dvec3(0.0, 1.5, 0.0));
    return d;
}

// The built-in types plus "pass", a layer -> layer node that lets a graph have cycles.
inline NodeTypeRegistry registryWithPassNode() {
    NodeTypeRegistry r = makeBuiltinRegistry();
    NodeType pass;
    pass.name = "pass";
    pass.inputs = {{"in", PortType::Layer, true, ""}};
    pass.outputs = {{"out", PortType::Layer, false, ""}};
    pass.evaluate = [](const NodeEval& n, std::string_view) -> NodeValue { return n.inputs("in").front(); };
    r.registerType(pass);
    return r;
}

}  // namespace glint::test
