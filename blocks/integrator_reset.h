// The Integrator's reset input (blocks.md version 2): which changes of the reset signal reset
// the state. Each element of the reset signal is watched two ways: its located zero crossings
// (CrossingFires), and its sign from one major step to the next (ChangeFires), which catches
// the changes that come with a time event (a Step into the reset input) or, with
// zero_crossing: false, every change.
//
// Edges, as Simulink's: rising is a change from negative to zero or positive, or from zero to
// positive; falling the mirror image; either both. A level reset holds the state while the
// signal is nonzero (no edges).
#pragma once

#include <string>
#include <vector>

namespace wiresim {

class IntegratorReset {
 public:
  enum class Kind { kNone, kRising, kFalling, kEither, kLevel };

  // The texts of `reset`, in the order of Kind: "none", "rising", "falling", "either", "level".
  static const std::vector<std::string>& Names();
  // Reads the text of `reset`; throws ParamError for an unknown kind.
  static Kind Parse(const std::string& text);

  explicit IntegratorReset(Kind kind = Kind::kNone) : kind_(kind) {}
  Kind kind() const { return kind_; }
  bool active() const { return kind_ != Kind::kNone; }
  bool has_edges() const { return kind_ != Kind::kNone && kind_ != Kind::kLevel; }

  // Forgets the last major step's signs (the first major step of a run only records them).
  void Start(int reset_width);

  // A located crossing of element j at time t in direction +1 (rising) or -1 (falling).
  bool CrossingFires(int j, int direction, double t);

  // At a major step at time t the signal's element j is r: does its change since the last
  // major step fire? A change already handled as a located crossing at t does not fire again.
  bool ChangeFires(int j, double r, double t);

 private:
  bool Fires(int from_sign, int to_sign) const;

  static constexpr signed char kUnknown = 2;
  Kind kind_;
  std::vector<signed char> last_sign_;  // per element, at the last major step or crossing
  std::vector<double> crossed_at_;      // per element, the last located crossing
};

}  // namespace wiresim
