#include "engine/stepper.h"

#include "engine/cvode_stepper.h"
#include "engine/fixed_stepper.h"

namespace wiresim {

std::unique_ptr<Stepper> MakeStepper(const SimulationSettings& s, int num_states, double max_step,
                                     Stepper::Rhs rhs) {
  if (s.variable_step())
    return std::make_unique<CvodeStepper>(s, num_states, max_step, std::move(rhs));
  return std::make_unique<FixedStepper>(s, num_states, std::move(rhs));
}

}  // namespace wiresim
