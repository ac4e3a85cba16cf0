#include "slung/io/yaml_reader.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace slung::io {

namespace detail {
struct NodeRef {
  YAML::Node node;
};
}  // namespace detail

namespace {

using detail::NodeRef;

std::shared_ptr<const NodeRef> wrap(const YAML::Node& n) { return std::make_shared<const NodeRef>(NodeRef{n}); }

int lineOf(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.is_null() ? 0 : m.line + 1;
}

std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Sequence: return "a sequence";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
    default: return "an undefined value";
  }
}

std::string composeWhat(const std::string& file, int line, const std::string& key, const std::string& msg) {
  std::ostringstream s;
  s << file;
  if (line > 0) s << ":" << line;
  s << ": ";
  if (!key.empty()) s << key << ": ";
  s << msg;
  return s.str();
}

// Plain scalars only: a quoted "2.0" is a string, not a number.
bool isPlainScalar(const YAML::Node& n) { return n.IsScalar() && n.Tag() != "!"; }

}  // namespace

YamlError::YamlError(std::string file, int line, std::string key, std::string message)
    : std::runtime_error(composeWhat(file, line, key, message)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)),
      message_(std::move(message)) {}

YamlMap::YamlMap(std::shared_ptr<const NodeRef> node, std::shared_ptr<const std::string> file, std::string path,
                 int line)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)), line_(line) {}

std::string YamlMap::path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

int YamlMap::line() const { return line_; }

int YamlMap::line(std::string_view key) const {
  for (const auto& kv : node_->node) {
    if (kv.first.Scalar() == key) return lineOf(kv.first);
  }
  return line();
}

bool YamlMap::has(std::string_view key) const {
  for (const auto& kv : node_->node) {
    if (kv.first.Scalar() == key) return true;
  }
  return false;
}

std::vector<std::string> YamlMap::keys() const {
  std::vector<std::string> k;
  for (const auto& kv : node_->node) k.push_back(kv.first.Scalar());
  return k;
}

void YamlMap::fail(std::string_view key, const std::string& message) const {
  throw YamlError(*file_, line(key), path(key), message);
}

void YamlMap::failHere(const std::string& message) const { throw YamlError(*file_, line(), path_, message); }

void YamlMap::failAtPath(std::string_view key_path, const std::string& message) const {
  const std::size_t dot = key_path.find('.');
  if (dot == std::string_view::npos) fail(key_path, message);
  const std::string_view head = key_path.substr(0, dot);
  std::optional<YamlMap> sub;
  try {
    sub = optionalMap(head);
  } catch (const YamlError&) {  // present but not a mapping: the error is at that key
    fail(head, message);
  }
  if (!sub) fail(head, message);
  sub->failAtPath(key_path.substr(dot + 1), message);
}

void failValidation(const YamlMap& section, const FieldErrors& errors,
                    const std::function<std::string(const std::string&)>& key_of) {
  const auto key = [&](const std::string& field) { return key_of ? key_of(field) : field; };
  std::string message;
  for (const FieldError& e : errors) {
    if (!message.empty()) message += "; ";
    // Messages start with their field: name it as the file does.
    message += e.message.rfind(e.field, 0) == 0 ? key(e.field) + e.message.substr(e.field.size())
                                                : e.message;
  }
  const std::string first = errors.empty() ? std::string() : key(errors.front().field);
  std::string location;
  for (std::size_t i = 0; i < first.size(); ++i) {  // drop "[i]"
    if (first[i] == '[') i = first.find(']', i);
    else location += first[i];
    if (i == std::string::npos) break;
  }
  if (location.empty()) section.failHere(message);
  section.failAtPath(location, message);
}

std::shared_ptr<const NodeRef> YamlMap::value(std::string_view key) const {
  for (const auto& kv : node_->node) {
    if (kv.first.Scalar() == key) {
      if (kv.second.IsNull()) fail(key, "missing value");
      return wrap(kv.second);
    }
  }
  fail(key, "missing required key");
}

namespace {

template <class T>
struct Reader;

template <>
struct Reader<double> {
  static constexpr const char* kind = "a number";
  static bool read(const YAML::Node& n, double& out) {
    if (!isPlainScalar(n)) return false;
    // yaml-cpp accepts .nan/.inf; they are numbers in YAML and left to the validators.
    return YAML::convert<double>::decode(n, out);
  }
};
template <>
struct Reader<int> {
  static constexpr const char* kind = "an integer";
  static bool read(const YAML::Node& n, int& out) {
    if (!isPlainScalar(n)) return false;
    return YAML::convert<int>::decode(n, out);
  }
};
template <>
struct Reader<bool> {
  static constexpr const char* kind = "true or false";
  static bool read(const YAML::Node& n, bool& out) {
    if (!isPlainScalar(n)) return false;
    return YAML::convert<bool>::decode(n, out);
  }
};
template <>
struct Reader<std::string> {
  static constexpr const char* kind = "a string";
  static bool read(const YAML::Node& n, std::string& out) {
    if (!n.IsScalar()) return false;
    out = n.Scalar();
    return true;
  }
};

template <class E>
struct Reader<std::vector<E>> {
  static std::string kindText() { return std::string("a sequence of ") + Reader<E>::kind + "s"; }
  static bool read(const YAML::Node& n, std::vector<E>& out, const YamlMap& m, std::string_view key) {
    if (!n.IsSequence()) return false;
    out.clear();
    for (std::size_t i = 0; i < n.size(); ++i) {
      E e{};
      if (!Reader<E>::read(n[i], e)) {
        throw YamlError(m.file(), lineOf(n[i]), m.path(key) + "[" + std::to_string(i) + "]",
                        std::string("expected ") + Reader<E>::kind + ", got " + describe(n[i]));
      }
      out.push_back(std::move(e));
    }
    return true;
  }
};

template <class T>
T readValue(const YamlMap& m, std::string_view key, const YAML::Node& n) {
  T out{};
  bool ok;
  std::string kind;
  if constexpr (requires { Reader<T>::kindText(); }) {
    ok = Reader<T>::read(n, out, m, key);
    kind = Reader<T>::kindText();
  } else {
    ok = Reader<T>::read(n, out);
    kind = Reader<T>::kind;
  }
  if (!ok) throw YamlError(m.file(), m.line(key), m.path(key), "expected " + kind + ", got " + describe(n));
  return out;
}

}  // namespace

template <class T>
T YamlMap::get(std::string_view key) const {
  return readValue<T>(*this, key, value(key)->node);
}

template <class T>
T YamlMap::get(std::string_view key, const T& fallback) const {
  if (!has(key)) return fallback;
  return get<T>(key);
}

#define SLUNG_YAML_INSTANTIATE(T)                                 \
  template T YamlMap::get<T>(std::string_view) const;             \
  template T YamlMap::get<T>(std::string_view, const T&) const;
SLUNG_YAML_INSTANTIATE(double)
SLUNG_YAML_INSTANTIATE(int)
SLUNG_YAML_INSTANTIATE(bool)
SLUNG_YAML_INSTANTIATE(std::string)
SLUNG_YAML_INSTANTIATE(std::vector<double>)
SLUNG_YAML_INSTANTIATE(std::vector<std::string>)
#undef SLUNG_YAML_INSTANTIATE

YamlMap::Kind YamlMap::kind(std::string_view key) const {
  for (const auto& kv : node_->node) {
    if (kv.first.Scalar() != key) continue;
    switch (kv.second.Type()) {
      case YAML::NodeType::Sequence: return Kind::Sequence;
      case YAML::NodeType::Map: return Kind::Map;
      case YAML::NodeType::Scalar: return Kind::Scalar;
      default: return Kind::Null;
    }
  }
  fail(key, "missing required key");
}

namespace {
// Flow style; a scalar quoted in the source stays quoted (the reader takes it for a string).
void emitFlow(YAML::Emitter& out, const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map:
      out << YAML::Flow << YAML::BeginMap;
      for (const auto& kv : n) {
        out << YAML::Key;
        emitFlow(out, kv.first);
        out << YAML::Value;
        emitFlow(out, kv.second);
      }
      out << YAML::EndMap;
      break;
    case YAML::NodeType::Sequence:
      out << YAML::Flow << YAML::BeginSeq;
      for (const auto& item : n) emitFlow(out, item);
      out << YAML::EndSeq;
      break;
    case YAML::NodeType::Scalar:
      if (!isPlainScalar(n)) out << YAML::DoubleQuoted;
      out << n.Scalar();
      break;
    default:
      out << YAML::Null;
  }
}
}  // namespace

std::string YamlMap::yaml(std::string_view key) const {
  for (const auto& kv : node_->node) {
    if (kv.first.Scalar() != key) continue;
    YAML::Emitter out;
    emitFlow(out, kv.second);
    return out.c_str();
  }
  fail(key, "missing required key");
}

YamlMap YamlMap::map(std::string_view key) const {
  const auto v = value(key);
  if (!v->node.IsMap()) {
    throw YamlError(*file_, line(key), path(key), "expected a mapping, got " + describe(v->node));
  }
  return YamlMap(v, file_, path(key), line(key));
}

std::optional<YamlMap> YamlMap::optionalMap(std::string_view key) const {
  if (!has(key)) return std::nullopt;
  return map(key);
}

std::vector<YamlMap> YamlMap::maps(std::string_view key) const {
  const auto v = value(key);
  if (!v->node.IsSequence()) {
    throw YamlError(*file_, line(key), path(key),
                    "expected a sequence of mappings, got " + describe(v->node));
  }
  std::vector<YamlMap> out;
  for (std::size_t i = 0; i < v->node.size(); ++i) {
    const YAML::Node item = v->node[i];
    const std::string item_path = path(key) + "[" + std::to_string(i) + "]";
    if (!item.IsMap()) {
      throw YamlError(*file_, lineOf(item), item_path, "expected a mapping, got " + describe(item));
    }
    out.push_back(YamlMap(wrap(item), file_, item_path, lineOf(item)));
  }
  return out;
}

void YamlMap::allowOnly(std::initializer_list<std::string_view> allowed) const {
  allowOnly(std::vector<std::string_view>(allowed));
}

void YamlMap::allowOnly(const std::vector<std::string_view>& allowed) const {
  std::set<std::string> seen;
  for (const auto& kv : node_->node) {
    const std::string k = kv.first.Scalar();
    if (!seen.insert(k).second) throw YamlError(*file_, lineOf(kv.first), path(k), "duplicate key");
    bool known = false;
    for (auto a : allowed) known = known || a == k;
    if (!known) {
      std::string list;
      for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      throw YamlError(*file_, lineOf(kv.first), path(k), "unknown key (allowed: " + list + ")");
    }
  }
}

YamlFile YamlFile::parse(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw YamlError(name, e.mark.is_null() ? 0 : e.mark.line + 1, "", "YAML syntax error: " + e.msg);
  }
  auto file = std::make_shared<const std::string>(name);
  if (!root.IsMap()) {
    throw YamlError(name, lineOf(root), "", "expected a mapping at the top level, got " + describe(root));
  }
  return YamlFile(YamlMap(wrap(root), file, "", 1));
}

YamlFile YamlFile::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw YamlError(path, 0, "", "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse(buffer.str(), path);
}

}  // namespace slung::io
