// The run table of a sweep: which values run i takes. A run's values depend only on the sweep
// file and i, never on threads, ranks or the order in which runs finish.
#pragma once

#include <random>
#include <string>
#include <vector>

#include "engine/compiler.h"
#include "engine/sweep_file.h"

namespace wiresim {

struct RunPoint {
  long run = 0;
  long grid_point = 0;
  long draw = 0;
  std::vector<const YNode*> grid_values;  // parallel to SweepFile::grid
  std::vector<double> drawn;              // parallel to SweepFile::draws
};

// Run i is grid point i / runs (the last grid name varying fastest), draw i % runs; its draws
// come from a std::mt19937_64 seeded with seed + i, names in the order written.
RunPoint MakeRunPoint(const SweepFile& sweep, long run);

// blocks.md's uniform rule: one 64-bit output b gives (b >> 11) * 2^-53, in [0, 1).
double UniformDraw(std::mt19937_64& gen);
double Draw(const SweepDraw& d, std::mt19937_64& gen);

// The run's overrides for the compiler: set, then grid, then draws.
std::vector<ValueOverride> RunOverrides(const SweepFile& sweep, const RunPoint& point);
// Only `set` (the check before any run).
std::vector<ValueOverride> SetOverrides(const SweepFile& sweep);

// A value as the summary and --dry-run print it: numbers in the CSV number format, booleans
// true/false, a vector as its flow list "[1, 2]", text as written.
std::string ValueText(const YNode& value);
// One CSV field: quoted (quotes doubled) when it holds a comma, a quote or a line break, or when
// `force_quotes` (vector values are always quoted).
std::string CsvField(const std::string& text, bool force_quotes = false);
// A value as one summary field.
std::string ValueField(const YNode& value);

// The --dry-run line of a run: "7 delay=0.01 pid.zero_crossing=true Mp=1.02...".
std::string DryRunLine(const SweepFile& sweep, const RunPoint& point);

}  // namespace wiresim
