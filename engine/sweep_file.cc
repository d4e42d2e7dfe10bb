#include "engine/sweep_file.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>

#include "engine/diagnostics.h"
#include "engine/expression.h"
#include "engine/value.h"

namespace wiresim {

namespace {

constexpr long kMaxRuns = 1000000000;  // a sweep that asks for more is a mistake

struct MetricFunctionInfo {
  const char* name;
  MetricFunction function;
  int num_args;
};

constexpr MetricFunctionInfo kMetricFunctions[] = {
    {"final", MetricFunction::kFinal, 0},
    {"initial", MetricFunction::kInitial, 0},
    {"min", MetricFunction::kMin, 0},
    {"max", MetricFunction::kMax, 0},
    {"max_abs", MetricFunction::kMaxAbs, 0},
    {"mean", MetricFunction::kMean, 0},
    {"rms", MetricFunction::kRms, 0},
    {"integral", MetricFunction::kIntegral, 0},
    {"integral_abs", MetricFunction::kIntegralAbs, 0},
    {"integral_square", MetricFunction::kIntegralSquare, 0},
    {"at", MetricFunction::kAt, 1},
    {"settling_time", MetricFunction::kSettlingTime, 2},
    {"crossing_time", MetricFunction::kCrossingTime, 1},
};

std::string KnownList(const std::vector<std::string>& known) {
  std::string list;
  for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
  return list;
}

void CheckKeys(const YNode& map, const std::vector<std::string>& known, const std::string& where) {
  for (const YNode& key : map.keys()) {
    bool ok = false;
    for (const std::string& k : known) ok = ok || k == key.scalar();
    if (!ok)
      throw DiagramError(key.loc(), "unknown key '" + key.scalar() + "' in " + where +
                                        " (known: " + KnownList(known) + ")");
  }
}

const YNode& RequireMap(const YNode& node, const std::string& what) {
  if (!node.is_mapping())
    throw DiagramError(node.loc(), what + " must be a mapping, not " + node.KindName());
  return node;
}

double Number(const YNode& node, const std::string& what) {
  double x = 0;
  if (!node.is_scalar() || node.quoted() || !ParseYamlNumber(node.scalar(), &x) ||
      !std::isfinite(x))
    throw DiagramError(node.loc(), what + " must be a finite number, not " + node.KindName());
  return x;
}

long WholeNumber(const YNode& node, const std::string& what, long lo, long hi) {
  double x = Number(node, what);
  if (x != std::floor(x) || x < static_cast<double>(lo) || x > static_cast<double>(hi))
    throw DiagramError(node.loc(), what + " must be a whole number from " + std::to_string(lo) +
                                       " to " + std::to_string(hi) + ", not " + node.KindName());
  return static_cast<long>(x);
}

// A name as --set takes it: NAME, or BLOCK.PARAM through subsystems (each piece a name).
void CheckOverrideName(const YNode& key) {
  const std::string& name = key.scalar();
  size_t start = 0;
  while (true) {
    size_t dot = name.find('.', start);
    std::string piece = name.substr(start, dot == std::string::npos ? dot : dot - start);
    if (!IsValidName(piece))
      throw DiagramError(key.loc(), "'" + name + "' is not NAME or BLOCK.PARAM (as --set takes)");
    if (dot == std::string::npos) return;
    start = dot + 1;
  }
}

// Every name of set, grid and draw is given once.
class NameBook {
 public:
  void Add(const YNode& key, const std::string& section) {
    CheckOverrideName(key);
    auto [it, is_new] =
        seen_.emplace(key.scalar(), section + " at line " + std::to_string(key.loc().line));
    if (!is_new)
      throw DiagramError(key.loc(),
                         "'" + key.scalar() + "' is given twice (first in " + it->second + ")");
  }

 private:
  std::map<std::string, std::string> seen_;
};

SweepAxis ParseLinspace(const YNode& key, const YNode& spec) {
  const std::string what = "grid '" + key.scalar() + "'";
  CheckKeys(spec, {"from", "to", "count"}, what);
  const YNode* from = spec.Find("from");
  const YNode* to = spec.Find("to");
  const YNode* count = spec.Find("count");
  if (!from || !to || !count)
    throw DiagramError(spec.loc(),
                       what + " needs from, to and count ({from: 0, to: 1, count: 11})");
  double a = Number(*from, what + ": 'from'");
  double b = Number(*to, what + ": 'to'");
  long n = WholeNumber(*count, what + ": 'count'", 1, 10000000);
  SweepAxis axis{key.scalar(), key.loc(), {}};
  for (long k = 0; k < n; ++k) {
    double v = n == 1 ? a : a + (b - a) * static_cast<double>(k) / static_cast<double>(n - 1);
    axis.values.push_back(YNode::Scalar(FormatDouble(v), false, spec.loc()));
  }
  return axis;
}

std::vector<SweepAxis> ParseGrid(const YNode& grid, NameBook& names) {
  RequireMap(grid, "'grid'");
  std::vector<SweepAxis> axes;
  for (size_t i = 0; i < grid.size(); ++i) {
    const YNode& key = grid.keys()[i];
    const YNode& spec = grid.items()[i];
    names.Add(key, "grid");
    if (spec.is_mapping()) {
      axes.push_back(ParseLinspace(key, spec));
    } else if (spec.is_sequence()) {
      if (spec.size() == 0)
        throw DiagramError(spec.loc(), "grid '" + key.scalar() + "' has no values");
      axes.push_back({key.scalar(), key.loc(), spec.items()});
    } else {
      throw DiagramError(spec.loc(), "grid '" + key.scalar() +
                                         "' must be a list of values or {from, to, count}, not " +
                                         spec.KindName());
    }
  }
  return axes;
}

SweepDraw ParseDraw(const YNode& key, const YNode& spec) {
  const std::string what = "draw '" + key.scalar() + "'";
  if (!spec.is_mapping() || spec.size() != 1)
    throw DiagramError(spec.loc(), what +
                                       " must be one of {uniform: [a, b]}, {integer: [a, b]}, "
                                       "{normal: [mean, sd]}");
  CheckKeys(spec, {"uniform", "integer", "normal"}, what);
  const std::string& kind = spec.keys()[0].scalar();
  const YNode& list = spec.items()[0];
  if (!list.is_sequence() || list.size() != 2)
    throw DiagramError(list.loc(), what + ": '" + kind + "' takes a list of two numbers");
  SweepDraw d{key.scalar(), key.loc(), DrawKind::kUniform, 0, 0};
  d.a = Number(list.items()[0], what);
  d.b = Number(list.items()[1], what);
  if (kind == "uniform") {
    if (!(d.a <= d.b)) throw DiagramError(list.loc(), what + ": uniform [a, b] needs a <= b");
  } else if (kind == "integer") {
    d.kind = DrawKind::kInteger;
    const double limit = 9007199254740992.0;  // 2^53: every whole number up to it is a double
    if (d.a != std::floor(d.a) || d.b != std::floor(d.b) || !(d.a <= d.b) ||
        std::abs(d.a) > limit || std::abs(d.b) > limit)
      throw DiagramError(list.loc(), what + ": integer [a, b] needs whole numbers a <= b");
  } else {
    d.kind = DrawKind::kNormal;
    if (!(d.b >= 0)) throw DiagramError(list.loc(), what + ": normal [mean, sd] needs sd >= 0");
  }
  return d;
}

void ParseRandom(const YNode& random, NameBook& names, SweepFile* sweep) {
  RequireMap(random, "'random'");
  CheckKeys(random, {"runs", "seed", "draw"}, "'random'");
  const YNode* runs = random.Find("runs");
  if (runs == nullptr)
    throw DiagramError(random.loc(), "'random' needs 'runs' (the runs at each grid point)");
  sweep->random = true;
  sweep->runs_per_point = WholeNumber(*runs, "'runs'", 1, kMaxRuns);
  if (const YNode* seed = random.Find("seed")) {
    const std::string& s = seed->is_scalar() ? seed->scalar() : "";
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), sweep->seed);
    if (s.empty() || seed->quoted() || ec != std::errc() || end != s.data() + s.size())
      throw DiagramError(
          seed->loc(), "'seed' must be a whole number from 0 to 2^64 - 1, not " + seed->KindName());
  }
  if (const YNode* draw = random.Find("draw"); draw != nullptr && !draw->is_null()) {
    RequireMap(*draw, "'draw'");
    for (size_t i = 0; i < draw->size(); ++i) {
      names.Add(draw->keys()[i], "random.draw");
      sweep->draws.push_back(ParseDraw(draw->keys()[i], draw->items()[i]));
    }
  }
}

// Splits "f(a, g(b), c[2])" at the top-level commas inside the outer parentheses.
std::vector<std::string> SplitArgs(const std::string& inner) {
  std::vector<std::string> args;
  int depth = 0;
  std::string cur;
  for (char c : inner) {
    if (c == '(' || c == '[') ++depth;
    if (c == ')' || c == ']') --depth;
    if (c == ',' && depth == 0) {
      args.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  args.push_back(cur);
  for (std::string& a : args) {
    size_t b = a.find_first_not_of(" \t");
    size_t e = a.find_last_not_of(" \t");
    a = b == std::string::npos ? "" : a.substr(b, e - b + 1);
  }
  return args;
}

// "SCOPE.COLUMN" or "SCOPE.COLUMN[k]"; the scope may be dotted (a Scope inside a subsystem).
void ParseSeries(const std::string& text, const SourceLoc& loc, SweepMetric* m) {
  size_t bracket = text.find('[');
  std::string head = text.substr(0, bracket);
  size_t dot = head.rfind('.');
  bool ok = dot != std::string::npos && dot > 0 && IsValidName(head.substr(dot + 1));
  if (ok && bracket != std::string::npos) {
    std::string index = text.substr(bracket + 1);
    ok = index.size() >= 2 && index.back() == ']' && index[0] != '0' &&
         index.find_first_not_of("0123456789") == index.size() - 1;
  }
  if (!ok)
    throw DiagramError(loc, "metric '" + m->name + "': '" + text +
                                "' is not SCOPE.COLUMN or SCOPE.COLUMN[k] (k from 1)");
  m->scope = head.substr(0, dot);
  m->column = text.substr(dot + 1);
}

SweepMetric ParseMetric(const YNode& key, const YNode& value) {
  SweepMetric m;
  m.name = key.scalar();
  m.loc = value.loc();
  if (!IsValidName(m.name))
    throw DiagramError(key.loc(), "'" + m.name + "' is not a valid metric name");
  const std::string& text = value.is_scalar() ? value.scalar() : "";
  size_t open = text.find('(');
  if (open == std::string::npos || text.empty() || text.back() != ')')
    throw DiagramError(
        value.loc(),
        "metric '" + m.name + "' must be a call such as final(scope.x), not " + value.KindName());
  std::string fname = text.substr(0, open);
  while (!fname.empty() && fname.back() == ' ') fname.pop_back();
  int num_args = 0;
  if (!FindMetricFunction(fname, &m.function, &num_args)) {
    std::vector<std::string> known;
    for (const auto& f : kMetricFunctions) known.push_back(f.name);
    throw DiagramError(value.loc(), "metric '" + m.name + "': unknown function '" + fname +
                                        "' (known: " + KnownList(known) + ")");
  }
  std::vector<std::string> args = SplitArgs(text.substr(open + 1, text.size() - open - 2));
  if (static_cast<int>(args.size()) != num_args + 1)
    throw DiagramError(value.loc(), "metric '" + m.name + "': " + fname + " takes " +
                                        std::to_string(num_args + 1) + " argument" +
                                        (num_args ? "s" : "") + ", not " +
                                        std::to_string(args.size()));
  ParseSeries(args[0], value.loc(), &m);
  for (size_t k = 1; k < args.size(); ++k) {
    if (args[k].empty())
      throw DiagramError(
          value.loc(), "metric '" + m.name + "': argument " + std::to_string(k + 1) + " is empty");
    m.args.push_back(YNode::Scalar(args[k], false, value.loc()));
  }
  return m;
}

std::vector<SweepMetric> ParseMetrics(const YNode& metrics, const NameBook&) {
  RequireMap(metrics, "'metrics'");
  std::vector<SweepMetric> out;
  for (size_t i = 0; i < metrics.size(); ++i)
    out.push_back(ParseMetric(metrics.keys()[i], metrics.items()[i]));
  return out;
}

// Summary columns are unique: a metric may not share a name with a column before it.
void CheckColumnNames(const SweepFile& s, const YNode& metrics) {
  std::map<std::string, bool> taken{
      {"run", true}, {"status", true}, {"end_time", true}, {"steps", true}};
  for (const SweepAxis& a : s.grid) taken[a.name] = true;
  for (const SweepDraw& d : s.draws) taken[d.name] = true;
  for (size_t i = 0; i < s.metrics.size(); ++i)
    if (taken.count(s.metrics[i].name))
      throw DiagramError(metrics.keys()[i].loc(), "metric '" + s.metrics[i].name +
                                                      "' has the name of another summary column");
}

void ParseBody(const YNode& r, SweepFile* s) {
  CheckKeys(r,
            {"wiresim_sweep", "diagram", "description", "simulation", "set", "grid", "random",
             "metrics", "keep"},
            "the sweep file");
  const YNode* version = r.Find("wiresim_sweep");
  if (version == nullptr)
    throw DiagramError(r.loc(), "missing 'wiresim_sweep: 1' (the sweep format version)");
  if (!version->is_scalar() || version->scalar() != "1")
    throw DiagramError(version->loc(), "unsupported sweep format version " + version->KindName() +
                                           " (this wiresim reads version 1)");
  const YNode* diagram = r.Find("diagram");
  if (diagram == nullptr || !diagram->is_scalar() || diagram->scalar().empty())
    throw DiagramError(diagram ? diagram->loc() : r.loc(),
                       "'diagram' must name the diagram file (relative to the sweep file)");
  std::filesystem::path base = std::filesystem::path(s->path).parent_path();
  s->diagram = (base / diagram->scalar()).lexically_normal().string();
  s->diagram_loc = diagram->loc();
  if (const YNode* d = r.Find("description")) {
    if (!d->is_scalar()) throw DiagramError(d->loc(), "'description' must be text");
    s->description = d->scalar();
  }
  if (const YNode* sim = r.Find("simulation"); sim != nullptr && !sim->is_null())
    s->simulation = &RequireMap(*sim, "'simulation'");
  NameBook names;
  if (const YNode* set = r.Find("set"); set != nullptr && !set->is_null()) {
    RequireMap(*set, "'set'");
    for (size_t i = 0; i < set->size(); ++i) {
      names.Add(set->keys()[i], "set");
      s->sets.push_back({set->keys()[i].scalar(), set->keys()[i].loc(), &set->items()[i]});
    }
  }
  if (const YNode* grid = r.Find("grid"); grid != nullptr && !grid->is_null())
    s->grid = ParseGrid(*grid, names);
  if (const YNode* random = r.Find("random"); random != nullptr && !random->is_null())
    ParseRandom(*random, names, s);
  if (const YNode* metrics = r.Find("metrics"); metrics != nullptr && !metrics->is_null()) {
    s->metrics = ParseMetrics(*metrics, names);
    CheckColumnNames(*s, *metrics);
  }
  if (const YNode* keep = r.Find("keep")) {
    const std::string k = keep->is_scalar() ? keep->scalar() : "";
    if (k == "none")
      s->keep = KeepPolicy::kNone;
    else if (k == "failed")
      s->keep = KeepPolicy::kFailed;
    else if (k == "all")
      s->keep = KeepPolicy::kAll;
    else
      throw DiagramError(keep->loc(),
                         "'keep' must be none, failed or all, not " + keep->KindName());
  }
  double total = static_cast<double>(s->grid_points()) * static_cast<double>(s->runs_per_point);
  if (total > kMaxRuns)
    throw DiagramError(r.loc(), "the sweep has " + FormatDouble(total) + " runs (at most " +
                                    std::to_string(kMaxRuns) + ")");
}

SweepFile Build(YNode root, const std::string& path) {
  SweepFile s;
  s.path = path;
  s.root = std::make_shared<const YNode>(std::move(root));
  if (s.root->is_null())
    throw DiagramError({path, 1, 1}, "empty sweep file (expected 'wiresim_sweep: 1')");
  ParseBody(RequireMap(*s.root, "a sweep file"), &s);
  return s;
}

}  // namespace

bool FindMetricFunction(const std::string& name, MetricFunction* out, int* num_args) {
  for (const auto& f : kMetricFunctions) {
    if (name == f.name) {
      *out = f.function;
      *num_args = f.num_args;
      return true;
    }
  }
  return false;
}

const char* MetricFunctionName(MetricFunction fn) {
  for (const auto& f : kMetricFunctions)
    if (f.function == fn) return f.name;
  return "?";
}

long SweepFile::grid_points() const {
  double n = 1;
  for (const SweepAxis& a : grid) n *= static_cast<double>(a.values.size());
  return n > 2e9 ? 2000000000L : static_cast<long>(n);
}

SweepFile LoadSweepFile(const std::string& path) {
  return Build(ParseYamlFile(path, SourceLoc{path, 0, 0}), path);
}

SweepFile ParseSweepText(const std::string& text, const std::string& path) {
  return Build(ParseYaml(text, path), path);
}

}  // namespace wiresim
