// The `simulation:` settings of diagram-format.md.
#pragma once

#include <string>

#include "engine/diagnostics.h"

namespace wiresim {

class Workspace;
class YNode;

enum class SolverKind { kBdf, kAdams, kRk4, kEuler };
enum class LoopPolicy { kSolve, kError };

struct SimulationSettings {
  double start_time = 0;
  double stop_time = 10;
  SolverKind solver = SolverKind::kBdf;
  double rel_tol = 1e-6;
  double abs_tol = 1e-8;
  double max_step = 0;  // 0: unbounded
  double step = 1e-3;
  double output_interval = 0.01;
  LoopPolicy algebraic_loops = LoopPolicy::kSolve;
  int max_consecutive_zero_crossings = 1000;
  SourceLoc loc;  // of the simulation mapping, for errors about the settings as a whole

  bool variable_step() const { return solver == SolverKind::kBdf || solver == SolverKind::kAdams; }
};

// Reads the mapping (may be null), evaluating numbers over the top-level workspace.
SimulationSettings ReadSimulationSettings(const YNode* node, const Workspace& ws,
                                          const SourceLoc& file_loc);
// Checks the settings as a whole (after command-line overrides); `where` locates the error.
void ValidateSettings(const SimulationSettings& s, const SourceLoc& where);

const char* SolverName(SolverKind k);
bool ParseSolverName(const std::string& name, SolverKind* out);

}  // namespace wiresim
