#include "blocks/csv_table.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string_view>

#include "engine/diagnostics.h"

namespace wiresim {

namespace {

// A file this large is no table of a simulation input; the cap keeps a wrong path (a device, a
// disk image) from being read into memory.
constexpr std::uintmax_t kMaxBytes = 512u << 20;

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return s;
}

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t start = 0;
  while (true) {
    size_t comma = line.find(',', start);
    fields.push_back(Trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

double ParseCell(std::string_view text, const SourceLoc& loc) {
  double value = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(value)) {
    std::string shown(text.substr(0, 40));
    throw DiagramError(loc, "not a finite number: '" + shown + (text.size() > 40 ? "...'" : "'"));
  }
  return value;
}

}  // namespace

int CsvTable::Find(const std::string& name) const {
  for (size_t c = 0; c < header.size(); ++c)
    if (header[c] == name) return static_cast<int>(c);
  return -1;
}

CsvTable ReadCsvTable(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw DiagramError({path, 0, 0}, what + ": not a readable regular file");
  if (std::filesystem::file_size(path, ec) > kMaxBytes)
    throw DiagramError({path, 0, 0}, what + ": larger than 512 MB");
  std::ifstream in(path);
  if (!in) throw DiagramError({path, 0, 0}, what + ": cannot open the file");
  CsvTable table;
  table.path = path;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (Trim(line).empty()) continue;
    std::vector<std::string_view> fields = SplitFields(line);
    if (table.header.empty()) {
      for (std::string_view f : fields) table.header.emplace_back(f);
      table.columns.assign(fields.size(), {});
      continue;
    }
    if (fields.size() != table.header.size())
      throw DiagramError(
          {path, line_no, static_cast<int>(std::min(fields.size(), table.header.size())) + 1},
          "expected " + std::to_string(table.header.size()) +
              " fields (as the "
              "header), got " +
              std::to_string(fields.size()));
    for (size_t c = 0; c < fields.size(); ++c)
      table.columns[c].push_back(ParseCell(fields[c], {path, line_no, static_cast<int>(c) + 1}));
    table.lines.push_back(line_no);
  }
  if (table.header.empty()) throw DiagramError({path, 0, 0}, what + ": the file is empty");
  return table;
}

}  // namespace wiresim
