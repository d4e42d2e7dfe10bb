// Reading back what a run wrote into its output directory: the Scope CSVs and events.csv. Used
// by `wiresim plot` and `wiresim report`, which draw a finished run.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace wiresim::cli {

// The Scope CSVs of a run directory, sorted by name: every *.csv except the run's other
// tables (events.csv; a sweep's summary.csv and messages.csv).
std::vector<std::filesystem::path> ScopeCsvs(const std::string& dir);

// One Scope's CSV: the header and the columns as numbers (time first).
struct ScopeTable {
  std::vector<std::string> columns;         // "time", then the inputs
  std::vector<double> time;                 // one per row
  std::vector<std::vector<double>> values;  // values[c][row], c = column - 1
};
// Reads a Scope CSV; a cell that is not a number reads as NaN.
ScopeTable ReadScopeCsv(const std::string& path);

// The fields of one CSV line; double quotes protect commas ("a, b") and "" is a quote.
std::vector<std::string> SplitCsvLine(const std::string& line);

// Every line of a CSV file split into fields (the header first); empty when the file is absent.
std::vector<std::vector<std::string>> ReadCsvRows(const std::string& path);

}  // namespace wiresim::cli
