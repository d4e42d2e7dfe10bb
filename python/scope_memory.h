// Scope data kept in memory for the Python bindings: a RecordSink that stores, for every
// recording block, its rows as the CSV Recorder would write them (same instants, same
// decimation, never two rows at one instant). It runs without the GIL and touches no Python.
#pragma once

#include <string>
#include <vector>

#include "engine/compiled_diagram.h"
#include "engine/record_sink.h"

namespace wiresim::python {

struct ScopeRows {
  std::string name;                  // the block's flat name ("scope", "plant.scope")
  std::vector<std::string> columns;  // "time", then the inputs, as in the CSV header
  std::vector<double> values;        // row-major, columns.size() per row
  int block = 0;
  int decimation = 1;
  double last_time = 0;
  bool any = false;
};

class ScopeMemory : public RecordSink {
 public:
  explicit ScopeMemory(const CompiledDiagram& cd);
  void Record(const Evaluator& ev, double t, long grid_index, bool force) override;
  const std::vector<ScopeRows>& scopes() const { return scopes_; }

 private:
  std::vector<ScopeRows> scopes_;
};

}  // namespace wiresim::python
