#include "slung/io/file_kind.hpp"

#include <string>

namespace slung::io {
namespace {

// The key that gives a kind away, and what to tell the user about it.
std::string_view tellingKey(FileKind k) {
  switch (k) {
    case FileKind::Vehicle: return "vehicle";
    case FileKind::Scenario: return "reference";
    case FileKind::Plan: return "plan";
    case FileKind::Unknown: break;
  }
  return "";
}

std::string what(FileKind k) {
  switch (k) {
    case FileKind::Vehicle: return "a vehicle file (config/*.yaml, a `vehicle:` section)";
    case FileKind::Scenario: return "a simulator scenario (scenarios/*.yaml, with a `reference:`)";
    case FileKind::Plan: return "a plan file (plans/*.yaml, a `plan:` section)";
    case FileKind::Unknown: break;
  }
  return "a file of unknown kind";
}

std::string readBy(FileKind k) {
  switch (k) {
    case FileKind::Vehicle: return "`slung info --vehicle FILE` and a scenario's `vehicle:` key read it";
    case FileKind::Scenario: return "`slung sim FILE` and `slung compare FILE` read it";
    case FileKind::Plan: return "`slung plan FILE` reads it";
    case FileKind::Unknown: break;
  }
  return "";
}

}  // namespace

FileKind guessFileKind(const YamlMap& root) {
  if (root.has("plan")) return FileKind::Plan;
  if (root.has("reference")) return FileKind::Scenario;
  // A scenario's `vehicle:` is a file name; a vehicle file's is a mapping.
  if (root.has("vehicle")) {
    try {
      root.map("vehicle");
      return FileKind::Vehicle;
    } catch (const YamlError&) {
    }
  }
  return FileKind::Unknown;
}

void requireFileKind(const YamlMap& root, FileKind expected) {
  const FileKind actual = guessFileKind(root);
  if (actual == FileKind::Unknown || actual == expected) return;
  root.fail(tellingKey(actual),
            "this is " + what(actual) + ": " + readBy(actual) + "; here " + what(expected) + " is expected");
}

}  // namespace slung::io
