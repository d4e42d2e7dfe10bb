// The rows every Scope of one run recorded, kept in memory (sweeps, bindings) instead of CSV.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "engine/record_sink.h"

namespace wiresim {

struct CompiledDiagram;

class ScopeData {
 public:
  struct Scope {
    std::string name;                  // the block's dotted name
    std::vector<std::string> columns;  // "time" first, as in the CSV header
    std::vector<double> values;        // row-major, columns.size() values a row

    size_t rows() const { return columns.empty() ? 0 : values.size() / columns.size(); }
    int FindColumn(const std::string& column) const;  // -1 when absent
    // Column `c` of every row, into `out` (whose capacity a caller may keep from run to run).
    std::span<const double> Column(int c, std::vector<double>* out) const;
  };

  // Returns the new scope's index.
  int AddScope(std::string name, std::vector<std::string> columns);
  void AppendRow(int scope, double t, std::span<const double> values);
  void Clear() { scopes_.clear(); }

  const std::vector<Scope>& scopes() const { return scopes_; }
  std::vector<Scope>& mutable_scopes() { return scopes_; }
  const Scope* Find(const std::string& name) const;

  // Writes DIR/<scope>.csv for every scope, in the recorder's format. Throws
  // std::runtime_error when a file cannot be written.
  void WriteCsv(const std::string& dir) const;

 private:
  std::vector<Scope> scopes_;
};

// A RecordSink that keeps the rows the CSV Recorder would write (the same rows: decimation,
// never two at one instant, the last instant of a Stop) in a ScopeData. Give it to
// RunOptions::extra_sinks, with record = false to write no file.
class ScopeCapture : public RecordSink {
 public:
  ScopeCapture(const CompiledDiagram& cd, ScopeData* out);
  void Record(const Evaluator& ev, double t, long grid_index, bool force) override;
  // For another run of a diagram with the same Scopes (a sweep worker re-using its buffers,
  // the ScopeData's rows cleared): forgets the last recorded instants.
  void Rewind();

 private:
  struct Source {
    int block;
    int decimation;
    int scope;     // index in the ScopeData
    int ports;     // the block's inputs, recorded one after the other
    size_t width;  // their compiled widths added up: a row is 1 + width values
    double last_time;
  };
  ScopeData* out_;
  std::vector<Source> sources_;
};

}  // namespace wiresim
