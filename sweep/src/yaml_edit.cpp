#include "yaml_edit.hpp"

#include <cctype>
#include <variant>
#include <vector>

namespace slung::sweep::detail {
namespace {

using Step = std::variant<std::string, std::size_t>;

std::vector<Step> splitPath(const std::string& path) {
  std::vector<Step> steps;
  std::size_t i = 0;
  while (i < path.size()) {
    std::size_t j = i;
    while (j < path.size() && path[j] != '.' && path[j] != '[') ++j;
    if (j == i) throw PathError("'" + path + "' is not a key path");
    steps.emplace_back(path.substr(i, j - i));
    while (j < path.size() && path[j] == '[') {
      const std::size_t close = path.find(']', j);
      if (close == std::string::npos) throw PathError("'" + path + "' has an unclosed [");
      steps.emplace_back(static_cast<std::size_t>(std::stoul(path.substr(j + 1, close - j - 1))));
      j = close + 1;
    }
    i = j < path.size() && path[j] == '.' ? j + 1 : j;
  }
  return steps;
}

std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Scalar: return "the value '" + n.Scalar() + "'";
    default: return "nothing";
  }
}

void emitNode(YAML::Emitter& out, const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map:
      out << YAML::BeginMap;
      for (const auto& kv : n) {
        out << YAML::Key;
        emitNode(out, kv.first);
        out << YAML::Value;
        emitNode(out, kv.second);
      }
      out << YAML::EndMap;
      break;
    case YAML::NodeType::Sequence:
      out << YAML::Flow << YAML::BeginSeq;
      for (const auto& item : n) emitNode(out, item);
      out << YAML::EndSeq;
      break;
    case YAML::NodeType::Scalar:
      if (n.Tag() == "!") out << YAML::DoubleQuoted;
      out << n.Scalar();
      break;
    default:
      out << YAML::Null;
  }
}

}  // namespace

void setPath(YAML::Node& root, const std::string& path, const YAML::Node& value) {
  const std::vector<Step> steps = splitPath(path);
  YAML::Node cur = root;
  std::string at;  // the path walked so far, for messages
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const bool last = k + 1 == steps.size();
    if (const auto* name = std::get_if<std::string>(&steps[k])) {
      if (!cur.IsMap() && !cur.IsNull()) {
        throw PathError("'" + at + "' is " + describe(cur) + ", not a mapping with a key '" + *name + "'");
      }
      if (!at.empty()) at += '.';
      at += *name;
      if (last) {
        cur[*name] = value;
        return;
      }
      YAML::Node next = cur[*name];
      if (!next.IsDefined() || next.IsNull()) {
        cur[*name] = YAML::Node(YAML::NodeType::Map);
        next = cur[*name];
      }
      cur.reset(next);  // rebind (operator= would assign into the node)
    } else {
      const std::size_t index = std::get<std::size_t>(steps[k]);
      if (!cur.IsSequence()) throw PathError("'" + at + "' is " + describe(cur) + ", not a list");
      if (index >= cur.size()) {
        throw PathError("index " + std::to_string(index) + " is past the end of '" + at + "' (" +
                        std::to_string(cur.size()) + " entries)");
      }
      at += '[';
      at += std::to_string(index);
      at += ']';
      if (last) {
        cur[index] = value;
        return;
      }
      YAML::Node next = cur[index];
      cur.reset(next);
    }
  }
}

std::string emitYaml(const YAML::Node& root) {
  YAML::Emitter out;
  emitNode(out, root);
  return std::string(out.c_str()) + "\n";
}

YAML::Node parseValue(const std::string& text) { return YAML::Load(text); }

}  // namespace slung::sweep::detail
