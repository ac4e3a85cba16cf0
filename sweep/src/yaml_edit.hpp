#pragma once
// Editing a scenario's YAML tree: set a value at a dotted key path, and write the tree back out
// as a scenario file. Internal to slung::sweep (yaml-cpp stays out of the public headers).
#include <yaml-cpp/yaml.h>

#include <stdexcept>
#include <string>

namespace slung::sweep::detail {

/// Why a path could not be set (the caller names the sweep file's line).
struct PathError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Sets `path` ("a.b[2].c") in `root` to `value`, creating missing mappings on the way; an index
/// must name an existing entry. Throws PathError.
void setPath(YAML::Node& root, const std::string& path, const YAML::Node& value);

/// The tree as YAML text: mappings in block style, sequences in flow style, strings that were
/// quoted in the source quoted again (a quoted "2.0" stays a string for the strict reader).
std::string emitYaml(const YAML::Node& root);

/// One scalar or value from YAML text (throws YAML::Exception on bad text).
YAML::Node parseValue(const std::string& text);

}  // namespace slung::sweep::detail
