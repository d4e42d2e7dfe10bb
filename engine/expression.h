// Parameters and expressions: the diagram's workspace and what its values evaluate to.
//
// Expressions are scalar arithmetic in double precision, parsed by muparser (Debian's
// libmuparser), over the workspace's scalar names, the constants pi and e, and the functions of
// diagram-format.md (plus atan2). A value that is a bare name of a vector or matrix in the
// workspace evaluates to that vector or matrix; anything else that uses a non-scalar name is an
// error, since version 1 has no vector arithmetic.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/value.h"
#include "engine/yaml_tree.h"

namespace mu {
class Parser;
}

namespace wiresim {

// An ordered name -> value map, one per diagram file (subsystems have their own).
class Workspace {
 public:
  // Throws DiagramError at `loc` for a reserved name (pi, e, t, u, u1...) or a duplicate.
  void Define(const std::string& name, Value value, const SourceLoc& loc);
  const Value* Find(const std::string& name) const;
  const std::vector<std::string>& names() const { return order_; }
  bool empty() const { return order_.empty(); }

 private:
  std::map<std::string, Value> values_;
  std::vector<std::string> order_;
};

// True for names an expression can never bind to a workspace entry.
bool IsReservedName(const std::string& name);
// True for [A-Za-z_][A-Za-z0-9_]*.
bool IsValidName(const std::string& name);

// What a value is allowed to be, checked after evaluation.
struct ValueRules {
  bool allow_non_finite = false;  // .inf / -.inf literals (limits); never NaN from an expression
};

// Evaluates a YAML value (number, expression string, list, list of lists) in `ws`.
// `what` names the thing for messages ("parameter 'gain' of block 'k'").
Value EvaluateValue(const YNode& node, const Workspace& ws, const std::string& what,
                    ValueRules rules = {});

// Parses a plain YAML number the way YAML 1.2 does (300, -1.5e-3, .inf, -.inf, .nan).
bool ParseYamlNumber(const std::string& text, double* out);

// An expression compiled once and evaluated many times (Fcn). Variables are bound by name to
// doubles the caller owns; workspace scalars are folded in as constants.
class CompiledExpression {
 public:
  // `variables` are the names the caller will bind (u, u1, t, ...). Throws ParamError with a
  // clear message (undefined name, syntax error) for parameter `param`.
  CompiledExpression(const std::string& expr, const Workspace& ws,
                     const std::vector<std::string>& variables, const std::string& param);
  ~CompiledExpression();
  CompiledExpression(CompiledExpression&&) noexcept;
  CompiledExpression& operator=(CompiledExpression&&) noexcept;

  // An independent copy with the same bindings (a run's own evaluator: muparser keeps its
  // evaluation stack in the parser, so one parser must not evaluate on two threads at once).
  CompiledExpression Clone() const;

  // Binds variable `name` (one of those given at construction) to `*storage`.
  void Bind(const std::string& name, double* storage);
  // Binds names[i] to storage[i], all at once: one parse of the expression, not one per name.
  void Bind(const std::vector<std::string>& names, const std::vector<double*>& storage);
  bool Uses(const std::string& name) const;
  double Evaluate() const;

 private:
  CompiledExpression() = default;

  std::unique_ptr<mu::Parser> parser_;
  std::vector<std::string> used_;
};

}  // namespace wiresim
