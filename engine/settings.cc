#include "engine/settings.h"

#include <cmath>

#include "engine/expression.h"
#include "engine/yaml_tree.h"

namespace wiresim {

const char* SolverName(SolverKind k) {
  switch (k) {
    case SolverKind::kBdf:
      return "bdf";
    case SolverKind::kAdams:
      return "adams";
    case SolverKind::kRk4:
      return "rk4";
    case SolverKind::kEuler:
      return "euler";
  }
  return "?";
}

bool ParseSolverName(const std::string& name, SolverKind* out) {
  for (SolverKind k : {SolverKind::kBdf, SolverKind::kAdams, SolverKind::kRk4, SolverKind::kEuler})
    if (name == SolverName(k)) {
      *out = k;
      return true;
    }
  return false;
}

SimulationSettings ReadSimulationSettings(const YNode* node, const Workspace& ws,
                                          const SourceLoc& file_loc) {
  SimulationSettings s;
  s.loc = node ? node->loc() : file_loc;
  if (node == nullptr) return s;
  for (size_t i = 0; i < node->size(); ++i) {
    const YNode& key = node->keys()[i];
    const YNode& value = node->items()[i];
    const std::string& k = key.scalar();
    const std::string what = "simulation setting '" + k + "'";
    auto number = [&](bool allow_inf = false) {
      Value v = EvaluateValue(value, ws, what, {allow_inf});
      if (!v.is_scalar()) throw DiagramError(value.loc(), what + " must be a number");
      return v.scalar();
    };
    auto positive = [&](double x) {
      if (!(x > 0))
        throw DiagramError(value.loc(), what + " must be positive, got " + FormatDouble(x));
      return x;
    };
    if (k == "start_time") {
      s.start_time = number();
    } else if (k == "stop_time") {
      s.stop_time = number();
    } else if (k == "solver") {
      if (!value.is_scalar() || !ParseSolverName(value.scalar(), &s.solver))
        throw DiagramError(
            value.loc(), "unknown solver " + value.KindName() + " (known: bdf, adams, rk4, euler)");
    } else if (k == "rel_tol") {
      s.rel_tol = positive(number());
    } else if (k == "abs_tol") {
      s.abs_tol = positive(number());
    } else if (k == "max_step") {
      double m = positive(number(true));
      s.max_step = std::isinf(m) ? 0 : m;
    } else if (k == "step") {
      s.step = positive(number());
    } else if (k == "output_interval") {
      s.output_interval = positive(number());
    } else if (k == "algebraic_loops") {
      if (value.is_scalar() && value.scalar() == "solve") {
        s.algebraic_loops = LoopPolicy::kSolve;
      } else if (value.is_scalar() && value.scalar() == "error") {
        s.algebraic_loops = LoopPolicy::kError;
      } else {
        throw DiagramError(value.loc(),
                           "algebraic_loops must be 'solve' or 'error', not " + value.KindName());
      }
    } else if (k == "max_consecutive_zero_crossings") {
      double n = positive(number());
      if (n != std::floor(n) || n > 1e9)
        throw DiagramError(value.loc(), what + " must be a whole number");
      s.max_consecutive_zero_crossings = static_cast<int>(n);
    } else {
      throw DiagramError(key.loc(),
                         "unknown key '" + k +
                             "' in 'simulation' (known: start_time, stop_time, "
                             "solver, rel_tol, abs_tol, max_step, step, output_interval, "
                             "algebraic_loops, max_consecutive_zero_crossings)");
    }
  }
  return s;
}

void ValidateSettings(const SimulationSettings& s, const SourceLoc& where) {
  if (!(s.stop_time > s.start_time))
    throw DiagramError(where, "stop_time (" + FormatDouble(s.stop_time) +
                                  ") must be after start_time (" + FormatDouble(s.start_time) +
                                  ")");
  double span = s.stop_time - s.start_time;
  if (span / s.output_interval > 1e9)
    throw DiagramError(where, "output_interval " + FormatDouble(s.output_interval) +
                                  " gives more than 1e9 output rows; raise it");
  if (!s.variable_step() && span / s.step > 1e10)
    throw DiagramError(where,
                       "step " + FormatDouble(s.step) + " gives more than 1e10 steps; raise it");
}

}  // namespace wiresim
