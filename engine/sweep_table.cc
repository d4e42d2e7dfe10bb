#include "engine/sweep_table.h"

#include <cmath>

#include "engine/expression.h"
#include "engine/value.h"

namespace wiresim {

RunPoint MakeRunPoint(const SweepFile& sweep, long run) {
  RunPoint p;
  p.run = run;
  p.grid_point = run / sweep.runs_per_point;
  p.draw = run % sweep.runs_per_point;
  p.grid_values.resize(sweep.grid.size());
  long rest = p.grid_point;
  for (size_t k = sweep.grid.size(); k-- > 0;) {
    const long n = static_cast<long>(sweep.grid[k].values.size());
    p.grid_values[k] = &sweep.grid[k].values[rest % n];
    rest /= n;
  }
  std::mt19937_64 gen(sweep.seed + static_cast<std::uint64_t>(run));
  for (const SweepDraw& d : sweep.draws) p.drawn.push_back(Draw(d, gen));
  return p;
}

double UniformDraw(std::mt19937_64& gen) { return static_cast<double>(gen() >> 11) * 0x1.0p-53; }

double Draw(const SweepDraw& d, std::mt19937_64& gen) {
  switch (d.kind) {
    case DrawKind::kUniform:
      return d.a + (d.b - d.a) * UniformDraw(gen);
    case DrawKind::kInteger:
      return d.a + std::floor(UniformDraw(gen) * (d.b - d.a + 1));
    case DrawKind::kNormal: {
      const double u1 = UniformDraw(gen);
      const double u2 = UniformDraw(gen);
      const double z = std::sqrt(-2 * std::log(1 - u1)) * std::cos(2 * M_PI * u2);
      return d.a + d.b * z;
    }
  }
  return 0;
}

std::vector<ValueOverride> SetOverrides(const SweepFile& sweep) {
  std::vector<ValueOverride> out;
  for (const SweepSet& s : sweep.sets) out.push_back({s.name, *s.value, s.loc});
  return out;
}

std::vector<ValueOverride> RunOverrides(const SweepFile& sweep, const RunPoint& point) {
  std::vector<ValueOverride> out = SetOverrides(sweep);
  for (size_t k = 0; k < sweep.grid.size(); ++k)
    out.push_back({sweep.grid[k].name, *point.grid_values[k], sweep.grid[k].loc});
  for (size_t k = 0; k < sweep.draws.size(); ++k)
    out.push_back({sweep.draws[k].name,
                   YNode::Scalar(FormatDouble(point.drawn[k]), false, sweep.draws[k].loc),
                   sweep.draws[k].loc});
  return out;
}

std::string ValueText(const YNode& value) {
  if (value.is_scalar()) {
    const std::string& s = value.scalar();
    double x = 0;
    if (!value.quoted() && ParseYamlNumber(s, &x)) return FormatDouble(x);
    if (!value.quoted() && (s == "true" || s == "True")) return "true";
    if (!value.quoted() && (s == "false" || s == "False")) return "false";
    return s;
  }
  if (value.is_sequence()) {
    std::string s = "[";
    for (size_t i = 0; i < value.size(); ++i) s += (i ? ", " : "") + ValueText(value.items()[i]);
    return s + "]";
  }
  if (value.is_mapping()) {
    std::string s = "{";
    for (size_t i = 0; i < value.size(); ++i)
      s += (i ? ", " : "") + value.keys()[i].scalar() + ": " + ValueText(value.items()[i]);
    return s + "}";
  }
  return "";
}

std::string CsvField(const std::string& text, bool force_quotes) {
  if (!force_quotes && text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string ValueField(const YNode& value) {
  return CsvField(ValueText(value), !value.is_scalar());
}

std::string DryRunLine(const SweepFile& sweep, const RunPoint& point) {
  std::string line = std::to_string(point.run);
  for (size_t k = 0; k < sweep.grid.size(); ++k)
    line += " " + sweep.grid[k].name + "=" + ValueText(*point.grid_values[k]);
  for (size_t k = 0; k < sweep.draws.size(); ++k)
    line += " " + sweep.draws[k].name + "=" + FormatDouble(point.drawn[k]);
  return line;
}

}  // namespace wiresim
