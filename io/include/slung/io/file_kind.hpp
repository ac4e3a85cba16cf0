#pragma once
// The three kinds of YAML file slung reads, each in its own folder and read by its own command
// (docs/file-formats.md): vehicle files (config/), simulator scenarios (scenarios/, `slung sim`,
// `slung compare`) and plan files (plans/, `slung plan`). A loader handed a file of another kind
// says which command reads it, instead of reporting its first key as unknown.
#include "slung/io/yaml_reader.hpp"

#include <string_view>

namespace slung::io {

enum class FileKind {
  Vehicle,   ///< top-level `vehicle:` mapping (+ estimator, mpc, generator, se3)
  Scenario,  ///< top-level `reference:` (required in a scenario)
  Plan,      ///< top-level `plan:`
  Unknown,
};

/// The kind a file's top-level keys say it is.
FileKind guessFileKind(const YamlMap& root);

/// Throws YamlError at the telling key if `root` is clearly a file of another kind than
/// `expected`, naming what it is and which command reads it; returns otherwise (an unknown
/// layout is left to the loader's own key checks).
void requireFileKind(const YamlMap& root, FileKind expected);

}  // namespace slung::io
