// The `simulation:` settings of diagram-format.md.
#pragma once

#include <limits>
#include <memory>
#include <string>

#include "engine/diagnostics.h"

namespace wiresim {

class Workspace;
class YNode;
struct JacobianPattern;

enum class SolverKind { kBdf, kAdams, kRk4, kEuler };
enum class LoopPolicy { kSolve, kError };
// The Newton iteration's linear solver under bdf and adams (engine/jacobian_structure.h).
enum class LinearSolverKind { kAuto, kDense, kBand, kSparse };

struct SimulationSettings {
  double start_time = 0;
  double stop_time = 10;
  SolverKind solver = SolverKind::kBdf;
  double rel_tol = 1e-6;
  double abs_tol = 1e-8;
  // The largest step of bdf and adams: `auto` ((stop_time - start_time) / 50, as Simulink's),
  // else max_step (a positive number, or infinity for unbounded). Read it with MaxStepLimit().
  bool max_step_auto = true;
  double max_step = std::numeric_limits<double>::infinity();
  double step = 1e-3;
  double output_interval = 0.01;
  LoopPolicy algebraic_loops = LoopPolicy::kSolve;
  int max_consecutive_zero_crossings = 1000;
  LinearSolverKind linear_solver = LinearSolverKind::kAuto;
  // The Jacobian's lower and upper bandwidths from the diagram's structure, filled in by
  // WithJacobianStructure (engine/jacobian_structure.h) before the run; -1: not known.
  int jacobian_lower = -1, jacobian_upper = -1;
  // Which entries of the Jacobian may be nonzero (null: not computed or not known), for the
  // sparse solver's colored differences; filled in by WithJacobianStructure too.
  std::shared_ptr<const JacobianPattern> jacobian_pattern;
  SourceLoc loc;  // of the simulation mapping, for errors about the settings as a whole

  bool variable_step() const { return solver == SolverKind::kBdf || solver == SolverKind::kAdams; }
  // The step bound in force: the resolved `auto`, a number, or infinity.
  double MaxStepLimit() const { return max_step_auto ? (stop_time - start_time) / 50 : max_step; }
};

// Parses a max_step as written on the command line or in run records: "auto", a positive
// number, or ".inf" / "inf" (unbounded). Returns false, with `why`, for anything else.
bool ParseMaxStep(const std::string& text, SimulationSettings* s, std::string* why);
// The setting as the user would write it: "auto", ".inf" or the number.
std::string MaxStepText(const SimulationSettings& s);

// Reads the mapping (may be null), evaluating numbers over the top-level workspace.
SimulationSettings ReadSimulationSettings(const YNode* node, const Workspace& ws,
                                          const SourceLoc& file_loc);
// Checks the settings as a whole (after command-line overrides); `where` locates the error.
void ValidateSettings(const SimulationSettings& s, const SourceLoc& where);

const char* SolverName(SolverKind k);
bool ParseSolverName(const std::string& name, SolverKind* out);

}  // namespace wiresim
