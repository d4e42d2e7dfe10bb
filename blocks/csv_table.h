// A numeric table read from a CSV file with a header row (the CSV a Scope writes is one), for
// FromFile. Every problem is a DiagramError located in the CSV itself: FILE:LINE:COL, COL the
// 1-based field.
#pragma once

#include <string>
#include <vector>

namespace wiresim {

struct CsvTable {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<double>> columns;  // columns[c][row], parallel to header
  std::vector<int> lines;                    // the file's line number of each row
  int Find(const std::string& name) const;   // -1 when absent
};

// Reads `path`; `what` names the reader in messages ("FromFile 'data'").
CsvTable ReadCsvTable(const std::string& path, const std::string& what);

}  // namespace wiresim
