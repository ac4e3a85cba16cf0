#include "slung/common/validation.hpp"

#include <cmath>
#include <sstream>

namespace slung {

std::string joinMessages(const FieldErrors& errors) {
  std::string s;
  for (const auto& e : errors) {
    if (!s.empty()) s += "; ";
    s += e.message;
  }
  return s;
}

ValidationError::ValidationError(std::string_view what_struct, FieldErrors errors)
    : std::invalid_argument("invalid " + std::string(what_struct) + ": " + joinMessages(errors)),
      errors_(std::move(errors)) {}

void throwIfInvalid(std::string_view what_struct, FieldErrors errors) {
  if (!errors.empty()) throw ValidationError(what_struct, std::move(errors));
}

void FieldChecker::add(std::string_view field, double value, bool finite_required,
                       std::string_view range, std::string_view unit) {
  std::ostringstream msg;
  msg << field << " = " << value << " is out of range: must be";
  if (finite_required && !std::isfinite(value)) msg << " a finite number";
  if (!range.empty()) msg << ' ' << range;
  if (!unit.empty()) msg << ' ' << unit;
  errors_.push_back({std::string(field), value, msg.str()});
}

void FieldChecker::check(std::string_view field, double value, bool ok, std::string_view range,
                         std::string_view unit) {
  if (!(std::isfinite(value) && ok)) add(field, value, true, range, unit);
}

void FieldChecker::checkNotNan(std::string_view field, double value, bool ok,
                               std::string_view range, std::string_view unit) {
  if (std::isnan(value) || !ok) add(field, value, false, range, unit);
}

void FieldChecker::inRange(std::string_view field, double v, double lo, double hi,
                           std::string_view unit) {
  if (std::isfinite(v) && v >= lo && v <= hi) return;
  std::ostringstream range;
  range << "in [" << lo << ", " << hi << "]";
  add(field, v, true, range.str(), unit);
}

void FieldChecker::fail(std::string_view field, double value, std::string message) {
  errors_.push_back({std::string(field), value, std::move(message)});
}

void FieldChecker::nested(std::string_view prefix, FieldErrors errors) {
  const std::string p = std::string(prefix) + ".";
  for (auto& e : errors) {
    e.field = p + e.field;
    e.message = p + e.message;
    errors_.push_back(std::move(e));
  }
}

std::string FieldChecker::indexed(std::string_view field, Eigen::Index i) {
  return std::string(field) + "[" + std::to_string(i) + "]";
}

std::string FieldChecker::named(std::string_view field, std::span<const char* const> names,
                                Eigen::Index i) {
  const auto k = static_cast<std::size_t>(i);
  return k < names.size() ? std::string(field) + "." + names[k] : indexed(field, i);
}

}  // namespace slung
