#include "engine/expression.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <set>

#include <muParser.h>

namespace wiresim {

namespace {

double Atan2(double y, double x) { return std::atan2(y, x); }

// An expression as quoted in a message: a very long one (a million characters) is cut.
std::string Quoted(const std::string& expr) { return Excerpt(expr); }

// A parser with the language's constants and functions, and nothing bound yet. muparser's own
// constants _pi and _e (its _pi is 3.141592653589, 13 digits) are not the language's: only pi
// and e are.
std::unique_ptr<mu::Parser> MakeParser() {
  auto p = std::make_unique<mu::Parser>();
  p->ClearConst();
  p->DefineConst("pi", M_PI);
  p->DefineConst("e", M_E);
  p->DefineFun("atan2", Atan2);
  return p;
}

// Collects every name an expression uses, without knowing them beforehand.
double* CollectName(const char* /*name*/, void* user) {
  auto* slots = static_cast<std::vector<std::unique_ptr<double>>*>(user);
  slots->push_back(std::make_unique<double>(0.0));
  return slots->back().get();
}

std::vector<std::string> UsedNames(const std::string& expr, std::string* error, int* error_pos) {
  std::vector<std::unique_ptr<double>> slots;
  auto p = MakeParser();
  p->SetVarFactory(CollectName, &slots);
  std::vector<std::string> names;
  try {
    p->SetExpr(expr);
    for (const auto& [name, ptr] : p->GetUsedVar()) names.push_back(name);
  } catch (const mu::Parser::exception_type& e) {
    *error = e.GetMsg();
    *error_pos = e.GetPos();
  }
  return names;
}

// Where the first comma outside parentheses is (muparser reads "1, 2" as two expressions and
// gives the last), for the message that refuses it.
size_t TopLevelComma(const std::string& expr) {
  int depth = 0;
  for (size_t i = 0; i < expr.size(); ++i) {
    if (expr[i] == '(') ++depth;
    if (expr[i] == ')') --depth;
    if (expr[i] == ',' && depth == 0) return i;
  }
  return 0;
}

// The name a user who writes "inf" or "nan" meant, for the message about an undefined name.
std::string UndefinedNameHint(const std::string& name) {
  if (name == "inf" || name == "Inf" || name == "infinity")
    return "; infinity is written .inf (plain, unquoted)";
  if (name == "nan" || name == "NaN") return "; NaN is never a valid value";
  if (name == "_pi" || name == "_e")
    return "; the constants are pi and e (" + name + " is muparser's, not wiresim's)";
  return "";
}

SourceLoc OffsetLoc(const YNode& node, int pos) {
  SourceLoc loc = node.loc();
  if (pos >= 0 && node.scalar().find('\n') == std::string::npos)
    loc.column += pos + (node.quoted() ? 1 : 0);
  return loc;
}

double EvaluateScalarExpression(const YNode& node, const Workspace& ws, const std::string& what) {
  const std::string& expr = node.scalar();
  std::string error;
  int error_pos = -1;
  std::vector<std::string> names = UsedNames(expr, &error, &error_pos);
  if (!error.empty())
    throw DiagramError(OffsetLoc(node, error_pos),
                       what + ": cannot parse expression '" + Quoted(expr) + "': " + error);
  auto p = MakeParser();
  for (const std::string& name : names) {
    const Value* v = ws.Find(name);
    if (v == nullptr) {
      std::string known;
      for (const std::string& n : ws.names()) known += (known.empty() ? "" : ", ") + n;
      throw DiagramError(
          OffsetLoc(node, static_cast<int>(expr.find(name))),
          what + ": undefined name '" + Excerpt(name) + "' in '" + Quoted(expr) + "'" +
              (known.empty() ? " (the workspace is empty)" : " (defined: " + Excerpt(known) + ")") +
              UndefinedNameHint(name));
    }
    if (!v->is_scalar())
      throw DiagramError(node.loc(), what + ": '" + name + "' is " + v->ShapeName() +
                                         "; expressions work on scalars (write the name alone "
                                         "to use the whole " +
                                         (v->is_vector() ? "vector" : "matrix") + ")");
    p->DefineConst(name, v->scalar());
  }
  double x = 0;
  try {
    p->SetExpr(expr);
    x = p->Eval();
  } catch (const mu::Parser::exception_type& e) {
    throw DiagramError(OffsetLoc(node, e.GetPos()),
                       what + ": cannot evaluate '" + Quoted(expr) + "': " + e.GetMsg());
  }
  if (p->GetNumResults() > 1)
    throw DiagramError(OffsetLoc(node, static_cast<int>(TopLevelComma(expr))),
                       what + ": '" + Quoted(expr) + "' is " + std::to_string(p->GetNumResults()) +
                           " expressions separated by commas; a value is one expression (write "
                           "a list, [1, 2], for a vector)");
  return x;
}

void CheckFinite(double x, bool from_literal, const YNode& node, const std::string& what,
                 ValueRules rules) {
  if (std::isnan(x))
    throw DiagramError(node.loc(),
                       what + ": '" + Excerpt(node.scalar()) + "' is not a number (NaN)");
  if (std::isinf(x) && !(from_literal && rules.allow_non_finite)) {
    throw DiagramError(node.loc(),
                       what + ": '" + Excerpt(node.scalar()) + "' is infinite" +
                           (from_literal ? " where a finite value is needed"
                                         : " (a division by zero?); a finite value is needed"));
  }
}

double EvaluateScalarNode(const YNode& node, const Workspace& ws, const std::string& what,
                          ValueRules rules) {
  double x = 0;
  if (!node.quoted() && ParseYamlNumber(node.scalar(), &x)) {
    CheckFinite(x, true, node, what, rules);
    return x;
  }
  x = EvaluateScalarExpression(node, ws, what);
  CheckFinite(x, false, node, what, rules);
  return x;
}

}  // namespace

bool IsValidName(const std::string& name) {
  if (name.empty()) return false;
  auto head = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; };
  if (!head(name[0])) return false;
  for (char c : name)
    if (!head(c) && !std::isdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

bool IsReservedName(const std::string& name) {
  static const std::set<std::string> kReserved = {
      "pi",   "e",     "t",    "u",    "sin",  "cos",  "tan",  "asin",  "acos",
      "atan", "atan2", "sinh", "cosh", "tanh", "exp",  "log",  "log10", "sqrt",
      "abs",  "min",   "max",  "ln",   "log2", "sign", "rint", "sum",   "avg"};
  if (kReserved.count(name)) return true;
  // u1, u2, ... name Fcn inputs.
  if (name.size() > 1 && name[0] == 'u' &&
      name.find_first_not_of("0123456789", 1) == std::string::npos)
    return true;
  return false;
}

void Workspace::Define(const std::string& name, Value value, const SourceLoc& loc) {
  if (!IsValidName(name))
    throw DiagramError(loc, "'" + name + "' is not a valid name ([A-Za-z_][A-Za-z0-9_]*)");
  if (IsReservedName(name))
    throw DiagramError(loc, "'" + name +
                                "' is reserved (a constant, function or Fcn input "
                                "name) and cannot be a parameter name");
  if (!values_.count(name)) order_.push_back(name);
  values_[name] = std::move(value);
}

const Value* Workspace::Find(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() ? nullptr : &it->second;
}

bool ParseYamlNumber(const std::string& text, double* out) {
  if (text.empty()) return false;
  std::string s = text;
  bool neg = false;
  size_t i = 0;
  if (s[0] == '+' || s[0] == '-') {
    neg = s[0] == '-';
    i = 1;
  }
  std::string rest = s.substr(i);
  if (rest == ".inf" || rest == ".Inf" || rest == ".INF") {
    *out = neg ? -INFINITY : INFINITY;
    return true;
  }
  if (i == 0 && (rest == ".nan" || rest == ".NaN" || rest == ".NAN")) {
    *out = NAN;
    return true;
  }
  // Digits, one optional point, an optional exponent: what YAML 1.2's core schema calls a float.
  bool digits = false, point = false;
  size_t k = 0;
  for (; k < rest.size() && (std::isdigit(static_cast<unsigned char>(rest[k])) || rest[k] == '.');
       ++k) {
    if (rest[k] == '.') {
      if (point) return false;
      point = true;
    } else {
      digits = true;
    }
  }
  if (!digits) return false;
  if (k < rest.size()) {
    if (rest[k] != 'e' && rest[k] != 'E') return false;
    ++k;
    if (k < rest.size() && (rest[k] == '+' || rest[k] == '-')) ++k;
    if (k >= rest.size()) return false;
    for (; k < rest.size(); ++k)
      if (!std::isdigit(static_cast<unsigned char>(rest[k]))) return false;
  }
  const char* begin = s.c_str() + (s[0] == '+' ? 1 : 0);
  char* end = nullptr;
  double x = std::strtod(begin, &end);
  if (end != s.c_str() + s.size()) return false;
  *out = x;
  return true;
}

Value EvaluateValue(const YNode& node, const Workspace& ws, const std::string& what,
                    ValueRules rules) {
  if (node.is_scalar()) {
    // A bare name of a vector or matrix stands for the whole value.
    if (const Value* v = ws.Find(node.scalar()); v != nullptr && !v->is_scalar()) return *v;
    return Value(EvaluateScalarNode(node, ws, what, rules));
  }
  if (node.is_sequence()) {
    if (node.size() == 0) return Value::Vector(Eigen::VectorXd(0));
    bool all_lists = !node.is_compact(), any_list = false;  // compact: plain scalars only
    if (!node.is_compact()) {
      for (const YNode& item : node.items()) {
        all_lists = all_lists && item.is_sequence();
        any_list = any_list || item.is_sequence();
      }
    }
    if (!any_list) {
      Eigen::VectorXd v(node.size());
      size_t i = 0;
      node.ForEachItem([&](const YNode& item) {
        if (!item.is_scalar())
          throw DiagramError(item.loc(), what +
                                             ": a list element must be a number or an "
                                             "expression, not " +
                                             item.KindName());
        v(i++) = EvaluateScalarNode(item, ws, what, rules);
      });
      return Value::Vector(v);
    }
    if (!all_lists)
      throw DiagramError(node.loc(), what +
                                         ": a matrix is a list of lists; this list mixes "
                                         "numbers and lists");
    const size_t cols = node.items()[0].size();
    Eigen::MatrixXd m(node.size(), cols);
    for (size_t r = 0; r < node.size(); ++r) {
      const YNode& row = node.items()[r];
      if (row.size() != cols)
        throw DiagramError(row.loc(), what + ": matrix row " + std::to_string(r + 1) + " has " +
                                          std::to_string(row.size()) + " elements, row 1 has " +
                                          std::to_string(cols));
      size_t c = 0;
      row.ForEachItem([&](const YNode& item) {
        if (!item.is_scalar())
          throw DiagramError(item.loc(), what +
                                             ": a matrix element must be a number or an "
                                             "expression, not " +
                                             item.KindName());
        m(r, c++) = EvaluateScalarNode(item, ws, what, rules);
      });
    }
    return Value::Matrix(m);
  }
  throw DiagramError(node.loc(),
                     what + ": expected a number, an expression or a list, not " + node.KindName());
}

CompiledExpression::CompiledExpression(const std::string& expr, const Workspace& ws,
                                       const std::vector<std::string>& variables,
                                       const std::string& param)
    : parser_(MakeParser()) {
  std::string error;
  int pos = -1;
  std::vector<std::string> names = UsedNames(expr, &error, &pos);
  if (!error.empty()) throw ParamError(param, "cannot parse '" + Quoted(expr) + "': " + error);
  static double dummy = 0;
  for (const std::string& name : names) {
    bool is_variable = false;
    for (const std::string& v : variables) is_variable = is_variable || v == name;
    if (is_variable) {
      parser_->DefineVar(name, &dummy);
      used_.push_back(name);
      continue;
    }
    const Value* v = ws.Find(name);
    if (v == nullptr) {
      std::string known;
      for (const std::string& n : variables) known += (known.empty() ? "" : ", ") + n;
      for (const std::string& n : ws.names()) known += (known.empty() ? "" : ", ") + n;
      throw ParamError(param, "undefined name '" + Excerpt(name) + "' in '" + Quoted(expr) +
                                  "' (known: " + Excerpt(known) + ")" + UndefinedNameHint(name));
    }
    if (!v->is_scalar())
      throw ParamError(param,
                       "'" + name + "' is " + v->ShapeName() + "; Fcn expressions work on scalars");
    parser_->DefineConst(name, v->scalar());
  }
  try {
    parser_->SetExpr(expr);
    parser_->Eval();  // parse now, so that the first evaluation in a run does not allocate
  } catch (const mu::Parser::exception_type& e) {
    throw ParamError(param, "cannot parse '" + Quoted(expr) + "': " + e.GetMsg());
  }
  if (parser_->GetNumResults() > 1)
    throw ParamError(param, "'" + Quoted(expr) +
                                "' is several expressions separated by commas; an expression "
                                "gives one value");
}

CompiledExpression::~CompiledExpression() = default;
CompiledExpression::CompiledExpression(CompiledExpression&&) noexcept = default;
CompiledExpression& CompiledExpression::operator=(CompiledExpression&&) noexcept = default;

CompiledExpression CompiledExpression::Clone() const {
  CompiledExpression copy;
  copy.parser_ = std::make_unique<mu::Parser>(*parser_);
  copy.used_ = used_;
  return copy;
}

void CompiledExpression::Bind(const std::string& name, double* storage) {
  if (!Uses(name)) return;
  parser_->DefineVar(name, storage);
  parser_->Eval();  // re-parse with the new binding now rather than in the hot path
}

void CompiledExpression::Bind(const std::vector<std::string>& names,
                              const std::vector<double*>& storage) {
  bool bound = false;
  for (size_t i = 0; i < names.size(); ++i) {
    if (!Uses(names[i])) continue;
    parser_->DefineVar(names[i], storage[i]);
    bound = true;
  }
  if (bound) parser_->Eval();  // re-parse with the new bindings now rather than in the hot path
}

bool CompiledExpression::Uses(const std::string& name) const {
  for (const std::string& n : used_)
    if (n == name) return true;
  return false;
}

double CompiledExpression::Evaluate() const { return parser_->Eval(); }

}  // namespace wiresim
