#include "python/scope_memory.h"

#include "engine/evaluator.h"
#include "engine/recorder.h"

namespace wiresim::python {

ScopeMemory::ScopeMemory(const CompiledDiagram& cd) {
  for (size_t b = 0; b < cd.flat.blocks.size(); ++b) {
    const Block& block = *cd.flat.blocks[b].block;
    if (!block.records_inputs()) continue;
    ScopeRows s;
    s.name = cd.flat.blocks[b].name;
    s.columns = Recorder::ColumnNames(cd, static_cast<int>(b));
    s.block = static_cast<int>(b);
    s.decimation = block.record_decimation();
    scopes_.push_back(std::move(s));
  }
}

void ScopeMemory::Record(const Evaluator& ev, double t, long grid_index, bool force) {
  for (ScopeRows& s : scopes_) {
    if (!force && grid_index % s.decimation != 0) continue;
    if (s.any && t <= s.last_time) continue;  // as the CSV: never two rows at one instant
    s.any = true;
    s.last_time = t;
    s.values.push_back(t);
    const Block& b = *ev.diagram().flat.blocks[s.block].block;
    for (size_t i = 0; i < b.inputs().size(); ++i)
      for (double v : ev.input(s.block, static_cast<int>(i))) s.values.push_back(v);
  }
}

}  // namespace wiresim::python
