// A sweep file (wiresim_sweep: 1): one diagram, a grid of values, random draws, metrics.
//
// Parsing checks everything that can be checked without the diagram: keys, shapes, ranges,
// names given twice, metric calls. Every error is a DiagramError at FILE:LINE:COL of the sweep
// file, raised before any run.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/yaml_tree.h"

namespace wiresim {

// One fixed override of `set:`, as --set NAME=VALUE.
struct SweepSet {
  std::string name;
  SourceLoc loc;  // of the name
  const YNode* value;
};

// One name of `grid:` and its values, in the order written.
struct SweepAxis {
  std::string name;
  SourceLoc loc;
  std::vector<YNode> values;  // each one value (a list inside the list is a vector value)
};

enum class DrawKind { kUniform, kInteger, kNormal };

// One name of `random.draw:`.
struct SweepDraw {
  std::string name;
  SourceLoc loc;
  DrawKind kind;
  double a, b;  // [a, b] for uniform and integer; mean and standard deviation for normal
};

enum class MetricFunction {
  kFinal,
  kInitial,
  kMin,
  kMax,
  kMaxAbs,
  kMean,
  kRms,
  kIntegral,
  kIntegralAbs,
  kIntegralSquare,
  kAt,
  kSettlingTime,
  kCrossingTime,
};

struct SweepMetric {
  std::string name;
  SourceLoc loc;  // of the call
  MetricFunction function;
  std::string scope;        // the Scope block (dotted through subsystems)
  std::string column;       // a column of its CSV: "x", or "theta[2]" for a vector element
  std::vector<YNode> args;  // numeric arguments: numbers or expressions over the run's names
};

enum class KeepPolicy { kNone, kFailed, kAll };

struct SweepFile {
  std::string path;
  std::string diagram;  // the diagram's path, relative to the sweep file resolved
  SourceLoc diagram_loc;
  std::string description;
  std::shared_ptr<const YNode> root;  // owns every node the fields below point into
  const YNode* simulation = nullptr;  // overrides of the diagram's settings, or null
  std::vector<SweepSet> sets;
  std::vector<SweepAxis> grid;
  bool random = false;
  long runs_per_point = 1;
  std::uint64_t seed = 0;
  std::vector<SweepDraw> draws;
  std::vector<SweepMetric> metrics;
  KeepPolicy keep = KeepPolicy::kNone;

  long grid_points() const;
  long total_runs() const { return grid_points() * runs_per_point; }
};

SweepFile LoadSweepFile(const std::string& path);
SweepFile ParseSweepText(const std::string& text, const std::string& path);

// The functions of the metrics table, by name, and how many numeric arguments each takes.
bool FindMetricFunction(const std::string& name, MetricFunction* out, int* num_args);
const char* MetricFunctionName(MetricFunction f);

}  // namespace wiresim
