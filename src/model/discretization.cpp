#include "slung/model/discretization.hpp"

namespace slung::model {

std::string_view toString(Discretization d) noexcept {
  switch (d) {
    case Discretization::Euler: return "euler";
    case Discretization::ZeroOrderHold: return "zoh";
  }
  return "unknown";
}

// The two state layouts every module uses, compiled once here.
template class Discretizer<ix::N, iu::N>;
template class Discretizer<ix::N_YAW, iu::N_YAW>;

}  // namespace slung::model
