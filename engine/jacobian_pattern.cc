// The sparsity pattern of df/dx from the sorted graph (engine/jacobian_structure.h): which
// states each output depends on, as ascending sets, propagated in execution order; then each
// block's derivatives depend on its own states and on everything its inputs depend on.
#include <algorithm>
#include <iterator>
#include <numeric>

#include "engine/jacobian_structure.h"

namespace wiresim {
namespace {

using StateSet = std::vector<int>;  // ascending state indices

class PatternBuilder {
 public:
  explicit PatternBuilder(const CompiledDiagram& cd) : cd_(cd), out_(cd.flat.blocks.size(), -1) {
    budget_ = 40L * (cd.num_states + static_cast<long>(cd.flat.edges.size())) + 10'000'000L;
  }

  // The states every block's outputs depend on; false when over the budget.
  bool PropagateOutputs() {
    for (const ScheduleItem& item : cd_.schedule) {
      StateSet set;
      if (item.block >= 0) {
        AddOwn(item.block, &set);
        AddInputs(item.block, /*feedthrough_only=*/true, &set);
        out_[static_cast<size_t>(item.block)] = Keep(std::move(set));
      } else if (item.loop >= 0) {
        // Every output of a loop is solved from everything the loop's members read.
        const AlgebraicLoop& loop = cd_.loops[static_cast<size_t>(item.loop)];
        for (int b : loop.order) AddOwn(b, &set);
        for (int b : loop.order) AddInputs(b, true, &set);
        const int k = Keep(std::move(set));
        for (int b : loop.order) out_[static_cast<size_t>(b)] = k;
      }
      if (spent_ > budget_) return false;
    }
    return true;
  }

  // The pattern: the rows of each block's states depend on its own states and on all its
  // inputs' sets. Null when over the budget.
  std::shared_ptr<const JacobianPattern> Build() {
    std::vector<int> with_states;
    for (size_t b = 0; b < cd_.flat.blocks.size(); ++b)
      if (cd_.flat.blocks[b].block->num_states() > 0) with_states.push_back(static_cast<int>(b));
    std::sort(with_states.begin(), with_states.end(), [&](int a, int b) {
      return cd_.info[static_cast<size_t>(a)].state_offset <
             cd_.info[static_cast<size_t>(b)].state_offset;
    });
    std::vector<std::pair<int, int>> entries;  // (column, row), rows ascending
    for (int b : with_states) {
      StateSet cols;
      AddOwn(b, &cols);
      AddInputs(b, /*feedthrough_only=*/false, &cols);
      const int first = cd_.info[static_cast<size_t>(b)].state_offset;
      const int m = cd_.flat.blocks[static_cast<size_t>(b)].block->num_states();
      spent_ += static_cast<long>(cols.size()) * m;
      if (spent_ > budget_) return nullptr;
      for (int r = first; r < first + m; ++r)
        for (int c : cols) entries.emplace_back(c, r);
    }
    return Compress(entries);
  }

 private:
  void AddOwn(int b, StateSet* set) {
    const int m = cd_.flat.blocks[static_cast<size_t>(b)].block->num_states();
    if (m == 0) return;
    StateSet own(static_cast<size_t>(m));
    std::iota(own.begin(), own.end(), cd_.info[static_cast<size_t>(b)].state_offset);
    Merge(own, set);
  }

  void AddInputs(int b, bool feedthrough_only, StateSet* set) {
    const auto& inputs = cd_.flat.blocks[static_cast<size_t>(b)].block->inputs();
    const auto& signals = cd_.info[static_cast<size_t>(b)].input_signals;
    for (size_t i = 0; i < inputs.size() && i < signals.size(); ++i) {
      if (signals[i] < 0 || (feedthrough_only && !inputs[i].direct_feedthrough)) continue;
      const int src = cd_.signals[static_cast<size_t>(signals[i])].block;
      const int k = out_[static_cast<size_t>(src)];
      if (k >= 0) {
        Merge(sets_[static_cast<size_t>(k)], set);
      } else {
        AddOwn(src, set);  // not (yet) evaluated: its outputs are its states
      }
    }
  }

  void Merge(const StateSet& from, StateSet* into) {
    if (from.empty()) return;
    if (into->empty()) {
      *into = from;
    } else {
      scratch_.clear();
      std::set_union(into->begin(), into->end(), from.begin(), from.end(),
                     std::back_inserter(scratch_));
      into->swap(scratch_);
    }
    spent_ += static_cast<long>(into->size());
  }

  int Keep(StateSet set) {
    sets_.push_back(std::move(set));
    return static_cast<int>(sets_.size()) - 1;
  }

  std::shared_ptr<const JacobianPattern> Compress(const std::vector<std::pair<int, int>>& e) {
    auto p = std::make_shared<JacobianPattern>();
    p->n = cd_.num_states;
    p->col_start.assign(static_cast<size_t>(p->n) + 1, 0);
    for (const auto& [c, r] : e) ++p->col_start[static_cast<size_t>(c) + 1];
    for (int j = 0; j < p->n; ++j)
      p->col_start[static_cast<size_t>(j) + 1] += p->col_start[static_cast<size_t>(j)];
    p->rows.resize(e.size());
    std::vector<int> next(p->col_start.begin(), p->col_start.end() - 1);
    for (const auto& [c, r] : e) {
      p->rows[static_cast<size_t>(next[static_cast<size_t>(c)]++)] = r;
      p->lower = std::max(p->lower, r - c);
      p->upper = std::max(p->upper, c - r);
    }
    return p;
  }

  const CompiledDiagram& cd_;
  std::vector<int> out_;  // per block: index into sets_, or -1 (its own states)
  std::vector<StateSet> sets_;
  StateSet scratch_;
  long spent_ = 0, budget_ = 0;
};

}  // namespace

std::shared_ptr<const JacobianPattern> ComputeJacobianPattern(const CompiledDiagram& cd) {
  if (cd.num_states == 0) return nullptr;
  PatternBuilder builder(cd);
  if (!builder.PropagateOutputs()) return nullptr;
  return builder.Build();
}

}  // namespace wiresim
