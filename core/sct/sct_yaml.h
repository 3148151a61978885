#pragma once
// Shared Control Templates as YAML files (docs/sct-yaml.md). Strict like every loader of
// user files: every error of a file is collected and reported as
// `file:line:col: message (key path)`; unknown keys are errors with a "did you mean";
// angles are degrees in YAML (keys ending in _deg), radians inside.
#include <string>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/sct/sct_template.h"

namespace scs::sct {

// All problems of one file, in file order. Empty = valid.
struct TemplateErrors {
  std::vector<Diagnostic> errors;
};

// Parses and checks a template: syntax, keys, units, frame references (builtin frames,
// `frames:` and the declared `objects:`), transitions to existing states, initial and
// goal states, the goal reachable from the initial state. The first error is returned;
// `all_errors` (if given) receives every one.
[[nodiscard]] Expected<Template> load_template_file(const std::string& path,
                                                    std::vector<Diagnostic>* all_errors = nullptr);
[[nodiscard]] Expected<Template> load_template_string(
    const std::string& yaml, const std::string& source_name,
    std::vector<Diagnostic>* all_errors = nullptr);
// YAML that loads back to an equal Template (angles written in degrees).
[[nodiscard]] std::string template_to_yaml(const Template& t);

// The shipped templates: <repo>/templates/*.yaml ("grasp", "pour", ...).
[[nodiscard]] std::string templates_dir();
[[nodiscard]] std::vector<std::string> shipped_template_names();
// A template file if `name_or_path` is one, else the shipped template of that name.
[[nodiscard]] Expected<Template> resolve_template(const std::string& name_or_path);

}  // namespace scs::sct
