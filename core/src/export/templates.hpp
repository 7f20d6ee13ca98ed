#pragma once
// The engine templates (core/src/export/templates/, docs/architecture.md "Engine
// templates"): the code of the packages in the engines' own languages, in files their own
// tools check (tests/engines), built into glint by cmake/EmbedText.cmake as the constants
// of export_templates.hpp (glint::export_detail::templates::kGodotGlintHighlightGd for
// templates/godot/glint_highlight.gd, and so on).

#include <map>
#include <string>
#include <string_view>

#include "export/export_templates.hpp"

namespace glint::export_detail {

// `text` (the template `name`, for messages) with every token GLINT_TEMPLATE_<KEY>
// replaced by values[KEY], and each section kept or dropped: the lines between a line
// holding GLINT_TEMPLATE_BEGIN_<S> and one holding GLINT_TEMPLATE_END_<S> stay when
// sections[S] is true, go otherwise; the marker lines go in both cases. A token or a
// section the maps do not name, or a value or section they name that the template does
// not use, is a bug in the writer: std::logic_error.
std::string fillTemplate(std::string_view name, std::string_view text, const std::map<std::string, std::string>& values,
                         const std::map<std::string, bool>& sections = {});

// `text` without one final newline: for a value whose token stands on a line of its own.
std::string chomp(std::string_view text);

}  // namespace glint::export_detail
