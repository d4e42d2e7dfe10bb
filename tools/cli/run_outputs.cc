#include "tools/cli/run_outputs.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>

namespace wiresim::cli {

namespace fs = std::filesystem;

std::vector<fs::path> ScopeCsvs(const std::string& dir) {
  std::vector<fs::path> csvs;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const fs::path& p = entry.path();
    std::string name = p.filename().string();
    if (p.extension() != ".csv" || name == "events.csv" || name == "summary.csv" ||
        name == "messages.csv")
      continue;
    csvs.push_back(p);
  }
  std::sort(csvs.begin(), csvs.end());
  return csvs;
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      fields.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  return fields;
}

std::vector<std::vector<std::string>> ReadCsvRows(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) rows.push_back(SplitCsvLine(line));
  return rows;
}

ScopeTable ReadScopeCsv(const std::string& path) {
  ScopeTable t;
  std::vector<std::vector<std::string>> rows = ReadCsvRows(path);
  if (rows.empty()) return t;
  t.columns = rows[0];
  t.values.assign(t.columns.size() > 0 ? t.columns.size() - 1 : 0, {});
  auto number = [](const std::string& s) {
    char* end = nullptr;
    double v = std::strtod(s.c_str(), &end);
    return end != s.c_str() && *end == '\0' ? v : NAN;
  };
  for (size_t r = 1; r < rows.size(); ++r) {
    if (rows[r].size() != t.columns.size()) break;  // a row cut short by a crash: stop there
    t.time.push_back(number(rows[r][0]));
    for (size_t c = 1; c < rows[r].size(); ++c) t.values[c - 1].push_back(number(rows[r][c]));
  }
  return t;
}

}  // namespace wiresim::cli
