#pragma once
// Strict YAML reading for every slung file (vehicle files, scenarios, tuning sections).
// Setup path only: everything here may allocate and throws YamlError.
//
// Strict means: a missing required key, a value of the wrong type, an unknown key (see
// allowOnly) and a duplicate key are errors, each naming the file, the key path and the line
// of the key (for a missing key: the line of the mapping's own key):
//
//   config/f450.yaml:7: vehicle.payload_mass: expected a number, got 'heavy'
//
// Typical loader:
//   YamlFile file = YamlFile::load(path);
//   YamlMap v = file.root().map("vehicle");
//   v.allowOnly({"uav_mass", "payload_mass"});
//   double m = v.get<double>("uav_mass");
//   double d = v.get<double>("payload_drag", 0.0);   // optional with default
//   if (m > 10) v.fail("uav_mass", "must be <= 10 kg");  // a loader's own check, same format
//
// yaml-cpp stays out of this header.
#include "slung/common/validation.hpp"

#include <functional>
#include <initializer_list>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace slung::io {

/// Every reading error. what() = "<file>:<line>: <key path>: <message>" (line omitted if unknown).
class YamlError : public std::runtime_error {
 public:
  YamlError(std::string file, int line, std::string key, std::string message);
  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }             ///< 1-based; 0 when unknown
  const std::string& key() const noexcept { return key_; }  ///< dotted path, e.g. "vehicle.pitch.gain"
  const std::string& message() const noexcept { return message_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
  std::string message_;
};

namespace detail {
struct NodeRef;  // wraps a YAML::Node (yaml_reader.cpp)
}

/// A YAML mapping being read strictly. Cheap to copy (shares the parsed document).
class YamlMap {
 public:
  /// True if `key` is present (with any value, null included).
  bool has(std::string_view key) const;
  /// Keys in file order.
  std::vector<std::string> keys() const;

  /// Required value. Supported T: double, int, bool, std::string, std::vector<double>,
  /// std::vector<std::string>. A double accepts integers ("2" → 2.0); an int rejects "1.5".
  template <class T>
  T get(std::string_view key) const;
  /// Optional value: `fallback` when the key is absent (present but wrong type is still an error).
  template <class T>
  T get(std::string_view key, const T& fallback) const;
  /// Optional value into `out`, which keeps its value (the default) when the key is absent.
  template <class T>
  void read(std::string_view key, T& out) const {
    out = get<T>(key, out);
  }

  /// What a present key holds (a required key: missing is an error).
  enum class Kind { Null, Scalar, Sequence, Map };
  Kind kind(std::string_view key) const;
  /// A present key's value re-emitted as YAML text (flow style), to be parsed again elsewhere:
  /// a sweep file carries scenario values it does not interpret itself.
  std::string yaml(std::string_view key) const;

  /// Required nested mapping.
  YamlMap map(std::string_view key) const;
  /// Nested mapping if present.
  std::optional<YamlMap> optionalMap(std::string_view key) const;
  /// Required sequence of mappings (e.g. a scenario's list of waypoints).
  std::vector<YamlMap> maps(std::string_view key) const;

  /// Rejects keys not in `allowed` (error at the unknown key's line, listing the allowed ones)
  /// and duplicate keys.
  void allowOnly(std::initializer_list<std::string_view> allowed) const;
  void allowOnly(const std::vector<std::string_view>& allowed) const;

  /// Throws YamlError at `key`'s line (the mapping's line if absent): for a loader's own checks.
  [[noreturn]] void fail(std::string_view key, const std::string& message) const;
  /// Throws YamlError at this mapping's line.
  [[noreturn]] void failHere(const std::string& message) const;
  /// Throws YamlError at `key_path`, a dotted path below this mapping ("weights.q.phi_l"), or
  /// at the deepest mapping of it the file has (a range check may fail on a default combined
  /// with a value the file set).
  [[noreturn]] void failAtPath(std::string_view key_path, const std::string& message) const;

  /// Dotted path of `key` in this mapping, e.g. "vehicle.pitch" + "gain".
  std::string path(std::string_view key) const;
  /// Dotted path of this mapping ("" for the root).
  const std::string& path() const noexcept { return path_; }
  /// 1-based line of `key` (of this mapping if absent).
  int line(std::string_view key) const;
  /// 1-based line of the key that opened this mapping (1 for the root, the item for a sequence).
  int line() const;
  const std::string& file() const noexcept { return *file_; }

 private:
  friend class YamlFile;
  YamlMap(std::shared_ptr<const detail::NodeRef> node, std::shared_ptr<const std::string> file,
          std::string path, int line);
  std::shared_ptr<const detail::NodeRef> value(std::string_view key) const;  // required
  std::shared_ptr<const detail::NodeRef> node_;
  std::shared_ptr<const std::string> file_;
  std::string path_;
  int line_;  // of the key that opened this mapping (1 for the root)
};

/// Throws YamlError for the validation errors (slung/common/validation.hpp) of the values read
/// from `section`: every message, at the first error's key. `key_of` maps a field of the
/// validated struct to its key path below `section` ("tuning.weights.q.phi_l" →
/// "weights.q.phi_l"; identity when empty); the messages name the fields by their key paths,
/// and a vector entry's "[i]" is dropped from the location. `errors` must not be empty.
[[noreturn]] void failValidation(const YamlMap& section, const FieldErrors& errors,
                                 const std::function<std::string(const std::string&)>& key_of = {});

/// A parsed YAML file whose root is a mapping.
class YamlFile {
 public:
  /// Reads and parses `path`. Errors: file missing/unreadable, YAML syntax (with its line),
  /// root not a mapping.
  static YamlFile load(const std::string& path);
  /// Parses `text`; `name` stands for the file name in messages.
  static YamlFile parse(const std::string& text, const std::string& name);

  YamlMap root() const { return root_; }
  const std::string& file() const noexcept { return root_.file(); }

 private:
  explicit YamlFile(YamlMap root) : root_(std::move(root)) {}
  YamlMap root_;
};

}  // namespace slung::io
