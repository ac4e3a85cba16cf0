#pragma once
// The one validation convention of every settings and parameters struct (qp, model, estimation,
// control, sim):
//
//   FieldErrors validate(const XSettings& s);        // every violation; empty when valid
//   const XSettings& requireValid(const XSettings& s);  // throws ValidationError, else returns s
//
// Constructors call requireValid (so they throw ValidationError, a std::invalid_argument);
// tools that report every problem at once (the YAML loaders) call validate. Each FieldError
// names the field, its value and the allowed range in one format:
//
//   "<field> = <value> is out of range: must be <range> [unit]"
//
// <field> is the path of the member in the validated struct: "payload_mass", "limits.tilt_max"
// (a nested struct), "position_std[2]" (a vector entry), "q.phi_l" (an entry of a vector in
// state or input order that the YAML files write as a mapping by name). Setup path only: all
// of this allocates.
#include <Eigen/Core>

#include <cmath>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace slung {

/// One rejected field.
struct FieldError {
  std::string field;    ///< path in the validated struct, e.g. "limits.tilt_max"
  double value = 0.0;   ///< the rejected value (may be NaN or ±inf)
  std::string message;  ///< e.g. "limits.tilt_max = 2 is out of range: must be in (0, 1.2] rad"
};

/// What validate() returns: every violation, in the order of the struct's fields; empty: valid.
using FieldErrors = std::vector<FieldError>;

/// "; "-joined messages.
std::string joinMessages(const FieldErrors& errors);

/// Thrown by requireValid() and so by every constructor taking settings or parameters.
/// what() = "invalid <struct>: <message>; <message>...".
class ValidationError : public std::invalid_argument {
 public:
  ValidationError(std::string_view what_struct, FieldErrors errors);
  const FieldErrors& errors() const noexcept { return errors_; }

 private:
  FieldErrors errors_;
};

/// Throws ValidationError(what_struct, errors) when `errors` is not empty.
void throwIfInvalid(std::string_view what_struct, FieldErrors errors);

/// Collects FieldErrors in the one message format. A value must be finite unless the check says
/// otherwise; a non-finite value gets "must be a finite number <range>". Allocates only for a
/// rejected field, so a runtime setter (MpcController::setTuning) can validate on the tick.
class FieldChecker {
 public:
  /// `value` must be finite and `ok`; `range` e.g. "> 0", "in [2, 400]"; `unit` e.g. "m/s".
  void check(std::string_view field, double value, bool ok, std::string_view range,
             std::string_view unit = {});
  /// Same, but ±inf may be allowed by `ok` (NaN never is): e.g. a time limit where inf means none.
  void checkNotNan(std::string_view field, double value, bool ok, std::string_view range,
                   std::string_view unit = {});

  void positive(std::string_view field, double v, std::string_view unit = {}) {
    check(field, v, v > 0.0, "> 0", unit);
  }
  void nonNegative(std::string_view field, double v, std::string_view unit = {}) {
    check(field, v, v >= 0.0, ">= 0", unit);
  }
  void finite(std::string_view field, double v, std::string_view unit = {}) {
    check(field, v, true, {}, unit);
  }
  /// In the closed interval [lo, hi].
  void inRange(std::string_view field, double v, double lo, double hi, std::string_view unit = {});

  /// Every entry of v, named "<field>[i]", > 0 (positive) or ≥ 0 (the name is built only for a
  /// rejected entry: checking valid settings allocates nothing).
  template <class Derived>
  void eachPositive(std::string_view field, const Eigen::DenseBase<Derived>& v,
                    std::string_view unit = {}) {
    for (Eigen::Index i = 0; i < v.size(); ++i)
      if (!(v(i) > 0.0) || !std::isfinite(v(i))) positive(indexed(field, i), v(i), unit);
  }
  template <class Derived>
  void eachNonNegative(std::string_view field, const Eigen::DenseBase<Derived>& v,
                       std::string_view unit = {}) {
    for (Eigen::Index i = 0; i < v.size(); ++i)
      if (!(v(i) >= 0.0) || !std::isfinite(v(i))) nonNegative(indexed(field, i), v(i), unit);
  }
  template <class Derived>
  void eachFinite(std::string_view field, const Eigen::DenseBase<Derived>& v,
                  std::string_view unit = {}) {
    for (Eigen::Index i = 0; i < v.size(); ++i)
      if (!std::isfinite(v(i))) finite(indexed(field, i), v(i), unit);
  }
  /// Entry i of v is named "<field>.<names[i]>" (a vector in state or input order).
  template <class Derived>
  void eachPositive(std::string_view field, const Eigen::DenseBase<Derived>& v,
                    std::span<const char* const> names, std::string_view unit = {}) {
    for (Eigen::Index i = 0; i < v.size(); ++i)
      if (!(v(i) > 0.0) || !std::isfinite(v(i))) positive(named(field, names, i), v(i), unit);
  }
  template <class Derived>
  void eachNonNegative(std::string_view field, const Eigen::DenseBase<Derived>& v,
                       std::span<const char* const> names, std::string_view unit = {}) {
    for (Eigen::Index i = 0; i < v.size(); ++i)
      if (!(v(i) >= 0.0) || !std::isfinite(v(i))) nonNegative(named(field, names, i), v(i), unit);
  }

  /// A rule that is no range (e.g. a combination of choices): `message` starts with the field.
  void fail(std::string_view field, double value, std::string message);

  /// Appends the errors of a nested struct, "<prefix>." put before each field and message.
  void nested(std::string_view prefix, FieldErrors errors);

  const FieldErrors& errors() const noexcept { return errors_; }
  FieldErrors take() noexcept { return std::move(errors_); }

 private:
  static std::string indexed(std::string_view field, Eigen::Index i);
  static std::string named(std::string_view field, std::span<const char* const> names,
                           Eigen::Index i);
  void add(std::string_view field, double value, bool finite_required, std::string_view range,
           std::string_view unit);

  FieldErrors errors_;
};

}  // namespace slung
