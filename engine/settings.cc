#include "engine/settings.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "engine/expression.h"
#include "engine/sparse_linear_solver.h"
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

bool ParseMaxStep(const std::string& text, SimulationSettings* s, std::string* why) {
  if (text == "auto") {
    s->max_step_auto = true;
    return true;
  }
  double m = 0;
  if (text == ".inf" || text == "inf" || text == ".Inf" || text == ".INF") {
    m = std::numeric_limits<double>::infinity();
  } else {
    char* end = nullptr;
    errno = 0;
    m = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || std::isnan(m) ||
        std::isinf(m)) {
      *why = "max_step must be 'auto', a positive number or .inf, got '" + text + "'";
      return false;
    }
  }
  if (!(m > 0)) {
    *why = "max_step must be positive, got '" + text + "'";
    return false;
  }
  s->max_step_auto = false;
  s->max_step = m;
  return true;
}

std::string MaxStepText(const SimulationSettings& s) {
  if (s.max_step_auto) return "auto";
  if (std::isinf(s.max_step)) return ".inf";
  return FormatDouble(s.max_step);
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
    // A tolerance below the smallest normal double (2.2e-308) is no tolerance CVODE can meet;
    // a subnormal one (1e-320) reached it unchecked.
    auto tolerance = [&](double x) {
      if (positive(x) < 2.2250738585072014e-308)
        throw DiagramError(value.loc(),
                           what + " must be at least 2.2e-308, got " + FormatDouble(x));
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
      s.rel_tol = tolerance(number());
    } else if (k == "abs_tol") {
      s.abs_tol = tolerance(number());
    } else if (k == "max_step") {
      if (value.is_scalar() && value.scalar() == "auto") {
        s.max_step_auto = true;
      } else {
        s.max_step_auto = false;
        s.max_step = positive(number(true));
      }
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
    } else if (k == "linear_solver") {
      const std::string v = value.is_scalar() ? value.scalar() : "";
      if (v == "auto") {
        s.linear_solver = LinearSolverKind::kAuto;
      } else if (v == "dense") {
        s.linear_solver = LinearSolverKind::kDense;
      } else if (v == "band") {
        s.linear_solver = LinearSolverKind::kBand;
      } else if (v == "sparse") {
        if (!HaveSparseSolver())
          throw DiagramError(value.loc(),
                             "linear_solver 'sparse' needs CVODE's KLU solver, which this build "
                             "lacks (install libsuitesparse-dev and rebuild SUNDIALS with "
                             "tools/build_sundials.sh); use 'band' or 'dense'");
        s.linear_solver = LinearSolverKind::kSparse;
      } else {
        throw DiagramError(
            value.loc(),
            "linear_solver must be 'auto', 'dense', 'band' or 'sparse', not " + value.KindName());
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
                             "algebraic_loops, max_consecutive_zero_crossings, linear_solver)");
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
