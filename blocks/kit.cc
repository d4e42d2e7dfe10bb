#include "blocks/kit.h"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "engine/yaml_tree.h"

namespace wiresim::kit {

namespace {

[[noreturn]] void Fail(const BlockTypeInfo& info, const std::string& what) {
  throw std::logic_error("block type '" + info.name + "': " + what);
}

// The checks that cost nothing; registration (at every process start) does only these.
void CheckShape(const BlockTypeInfo& info) {
  if (info.name.empty() || info.family.empty() || info.description.empty())
    Fail(info, "needs a name, a family and a description");
  std::set<std::string> names;
  for (const ParamSpec& spec : info.params) {
    if (!names.insert(spec.name).second) Fail(info, "parameter '" + spec.name + "' declared twice");
    if (spec.required && !spec.default_value.empty())
      Fail(info, "required parameter '" + spec.name + "' has a default");
  }
}

}  // namespace

void CheckInfo(const BlockTypeInfo& info) {
  CheckShape(info);
  for (const ParamSpec& spec : info.params) {
    if (spec.default_value.empty()) continue;
    try {
      ParseYaml(spec.default_value, "<default of " + spec.name + ">");
    } catch (const DiagramError& e) {
      Fail(info, "the default of '" + spec.name + "' is not YAML: " + e.message());
    }
  }
}

BlockTypeInfo Describe(BlockTypeInfo info, BlockFactory factory) {
  info.factory = std::move(factory);
  // Parsing every default as YAML here cost 2.9 M instructions at every start of every
  // process, half of `wiresim --version`; tests/startup_test.cc checks them for every
  // registered type instead.
  CheckShape(info);
  return info;
}

std::vector<ParamSpec> Params(std::initializer_list<std::vector<ParamSpec>> parts) {
  std::vector<ParamSpec> all;
  for (const std::vector<ParamSpec>& part : parts) all.insert(all.end(), part.begin(), part.end());
  return all;
}

std::vector<ParamSpec> LimitParams(const std::string& of) {
  return {{.name = "upper",
           .default_value = ".inf",
           .description = "upper limit " + of,
           .allow_non_finite = true},
          {.name = "lower",
           .default_value = "-.inf",
           .description = "lower limit " + of,
           .allow_non_finite = true}};
}

std::vector<ParamSpec> PidGainParams() {
  return {{.name = "P", .default_value = "1", .description = "proportional gain"},
          {.name = "I", .default_value = "0", .description = "integral gain"},
          {.name = "D", .default_value = "0", .description = "derivative gain"},
          {.name = "N",
           .default_value = "100",
           .unit = "rad/s",
           .description = "derivative filter coefficient, > 0"}};
}

ParamSpec SampleTimeParam() {
  return {.name = "sample_time",
          .required = true,
          .unit = "s",
          .description = "the sampling period, > 0"};
}

ParamSpec ChoiceParam(const std::string& name, std::vector<std::string> options,
                      const std::string& description) {
  std::string list;
  for (size_t i = 0; i < options.size(); ++i)
    list += (i == 0 ? "" : i + 1 == options.size() ? " or " : ", ") + ("\"" + options[i] + "\"");
  return {.name = name,
          .kind = ParamKind::kText,
          .default_value = "\"" + options.at(0) + "\"",
          .description = description + ": " + list,
          .choices = std::move(options)};
}

std::string BlockLabel(const std::string& name, const std::string& type) {
  return "block '" + name + "' (" + type + ")";
}

double Finite(const BlockParams& p, const std::string& name) {
  double x = p.Scalar(name);
  if (!std::isfinite(x)) throw ParamError(name, "must be finite, got " + FormatDouble(x));
  return x;
}

double Positive(const BlockParams& p, const std::string& name) {
  double x = p.Scalar(name);
  if (!std::isfinite(x) || !(x > 0))
    throw ParamError(name, "must be finite and positive, got " + FormatDouble(x));
  return x;
}

double NonNegative(const BlockParams& p, const std::string& name) {
  double x = p.Scalar(name);
  if (!std::isfinite(x) || !(x >= 0))
    throw ParamError(name, "must be finite and not negative, got " + FormatDouble(x));
  return x;
}

int Count(const BlockParams& p, const std::string& name, int lo, int hi) {
  int n = p.Integer(name);
  if (n < lo || n > hi)
    throw ParamError(name, "must be a whole number from " + std::to_string(lo) + " to " +
                               std::to_string(hi) + ", got " + std::to_string(n));
  return n;
}

int Choice(const BlockParams& p, const std::string& name, const std::vector<std::string>& options) {
  const std::string& text = p.Text(name);
  for (size_t i = 0; i < options.size(); ++i)
    if (options[i] == text) return static_cast<int>(i);
  std::string list;
  for (size_t i = 0; i < options.size(); ++i)
    list += (i == 0 ? "" : i + 1 == options.size() ? " or " : ", ") + ("\"" + options[i] + "\"");
  throw ParamError(name, "must be " + list + ", got \"" + text + "\"");
}

Broadcast ScalarOrVector(const BlockParams& p, const std::string& name, bool finite) {
  const Value& v = p.Numeric(name);
  if (v.is_matrix() && v.rows() != 1 && v.cols() != 1)
    throw ParamError(name, "expected a scalar or a vector, got " + v.ShapeName());
  Broadcast b;
  b.scalar = v.is_scalar();
  b.values = v.vector();
  if (b.values.size() == 0) throw ParamError(name, "must not be empty");
  for (double x : b.values) {
    if (std::isnan(x) || (finite && !std::isfinite(x)))
      throw ParamError(name, std::string("must be ") + (finite ? "finite" : "a number") + ", got " +
                                 v.ToString());
  }
  return b;
}

Eigen::VectorXd StrictlyIncreasing(const BlockParams& p, const std::string& name, int min_size) {
  Broadcast b = ScalarOrVector(p, name);
  if (b.values.size() < min_size)
    throw ParamError(name, "needs at least " + std::to_string(min_size) + " values, got " +
                               std::to_string(b.values.size()));
  for (Eigen::Index i = 1; i < b.values.size(); ++i)
    if (!(b.values[i] > b.values[i - 1]))
      throw ParamError(name, "must be strictly increasing, but value " + std::to_string(i + 1) +
                                 " (" + FormatDouble(b.values[i]) + ") is not above value " +
                                 std::to_string(i) + " (" + FormatDouble(b.values[i - 1]) + ")");
  return b.values;
}

Limits ReadLimits(const BlockParams& p, const std::string& upper_name,
                  const std::string& lower_name) {
  Limits l{.upper = p.Scalar(upper_name), .lower = p.Scalar(lower_name)};
  if (std::isnan(l.upper)) throw ParamError(upper_name, "must be a number, got NaN");
  if (std::isnan(l.lower)) throw ParamError(lower_name, "must be a number, got NaN");
  if (l.upper == -kInfinity) throw ParamError(upper_name, "the upper limit must not be -.inf");
  if (l.lower == kInfinity) throw ParamError(lower_name, "the lower limit must not be .inf");
  if (l.lower > l.upper)
    throw ParamError(lower_name, "the lower limit " + FormatDouble(l.lower) +
                                     " is above the upper limit " + FormatDouble(l.upper));
  return l;
}

int ResolvedWidth(const Block& block, int j) {
  int w = block.outputs().at(static_cast<size_t>(j)).width;
  if (w < 1) throw std::logic_error("internal error: output width still inherited in Setup()");
  return w;
}

void PropagateElementwiseElseScalar(WidthContext& ctx) {
  Block::PropagateElementwise(ctx);
  if (ctx.stage() == WidthContext::Stage::kDefault && ctx.output_width(0) == kInheritedWidth) {
    ctx.SetOutputWidth(0, 1);
    if (ctx.input_width(0) == kInheritedWidth) ctx.SetInputWidth(0, 1);
  }
}

void PropagateParamWidth(WidthContext& ctx, int n, const std::string& what) {
  int in = ctx.input_width(0);
  if (in != kInheritedWidth && in != 1 && in != n)
    throw WidthError("input has width " + std::to_string(in) + " but " + what + " has " +
                     std::to_string(n) + " elements (the input must have width " +
                     std::to_string(n) + " or 1)");
  ctx.SetOutputWidth(0, n);
  if (in == kInheritedWidth && ctx.stage() != WidthContext::Stage::kStrict) ctx.SetInputWidth(0, n);
}

int BandRegion(double x, double lo, double hi, int preferred) {
  if (x > hi) return 1;
  if (x < lo) return -1;
  if (x > lo && x < hi) return 0;
  if (lo == hi) return preferred;  // a band of width zero: every mode gives the same result
  const int outer = x == hi ? 1 : -1;
  return preferred == outer || preferred == 0 ? preferred : outer;
}

std::vector<std::string> NumberedNames(const std::string& prefix, int n) {
  std::vector<std::string> names;
  for (int i = 1; i <= n; ++i) names.push_back(prefix + std::to_string(i));
  return names;
}

void ElementModes::Resize(int n, int initial) {
  initial_ = initial;
  mode_.assign(static_cast<size_t>(n), initial);
  crossed_at_.assign(static_cast<size_t>(n), std::nan(""));
}

void ElementModes::Reset() {
  std::fill(mode_.begin(), mode_.end(), initial_);
  std::fill(crossed_at_.begin(), crossed_at_.end(), std::nan(""));
}

bool ElementModes::Follow(size_t i, int mode, bool on_threshold, double t) {
  if (on_threshold && crossed_at_[i] == t) return false;
  if (mode_[i] == mode) return false;
  mode_[i] = mode;
  return true;
}

void ElementModes::Cross(size_t i, int mode, double t) {
  mode_[i] = mode;
  crossed_at_[i] = t;
}

bool SignModes::Follow(std::span<const double> u, double t) {
  bool changed = false;
  for (size_t i = 0; i < modes_.size(); ++i) {
    int m = SignOf(Element(u, i));
    if (m == 0 && keep_at_zero_) continue;
    changed |= modes_.Follow(i, m, m == 0, t);
  }
  return changed;
}

void SignModes::Cross(std::span<const double> u, std::span<const int> directions, double t) {
  for (size_t i = 0; i < modes_.size(); ++i) {
    if (directions[i] == 0) continue;
    int m = SignOf(Element(u, i));
    modes_.Cross(i, m != 0 ? m : directions[i], t);
  }
}

}  // namespace wiresim::kit
