#include "blocks/integrator_reset.h"

#include <cmath>

#include "blocks/kit.h"
#include "engine/diagnostics.h"

namespace wiresim {

using kit::SignOf;

const std::vector<std::string>& IntegratorReset::Names() {
  static const std::vector<std::string> names = {"none", "rising", "falling", "either", "level"};
  return names;
}

IntegratorReset::Kind IntegratorReset::Parse(const std::string& text) {
  const std::vector<std::string>& names = Names();
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == text) return static_cast<Kind>(i);
  throw ParamError("reset",
                   "unknown reset '" + text + "' (known: none, rising, falling, either, level)");
}

void IntegratorReset::Start(int reset_width) {
  last_sign_.assign(reset_width, kUnknown);
  crossed_at_.assign(reset_width, std::nan(""));
}

bool IntegratorReset::Fires(int from, int to) const {
  const bool rising = (from < 0 && to >= 0) || (from == 0 && to > 0);
  const bool falling = (from > 0 && to <= 0) || (from == 0 && to < 0);
  switch (kind_) {
    case Kind::kRising:
      return rising;
    case Kind::kFalling:
      return falling;
    case Kind::kEither:
      return rising || falling;
    default:
      return false;
  }
}

bool IntegratorReset::CrossingFires(int j, int direction, double t) {
  if (direction == 0 || !has_edges()) return false;
  crossed_at_[j] = t;
  last_sign_[j] = static_cast<signed char>(direction);
  return Fires(-direction, direction);
}

bool IntegratorReset::ChangeFires(int j, double r, double t) {
  const int to = SignOf(r);
  const int from = last_sign_[j];
  if (t == crossed_at_[j]) return false;  // the crossing at t fired (or not) already
  last_sign_[j] = static_cast<signed char>(to);
  return from != kUnknown && Fires(from, to);
}

}  // namespace wiresim
