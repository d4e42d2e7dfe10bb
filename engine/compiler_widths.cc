// Width propagation: strict propagation (a block resolves a width only from complete
// information) to a fixed point; while widths are left, one bolder pass over the blocks
// (kPartial: resolve from what is known, as in a feedback loop; then kDefault: fall back to a
// default) and strict propagation again.
//
// Done literally, every round visits every block and every wire, and a chain of self-fed
// stages (each Sum reading its own Integrator back) leaves strict propagation stuck at every
// stage: a round per stage, quadratic (1.9 s for 8,000 blocks). The solver below makes the same
// calls in the same order, and leaves out only the visits that cannot change anything: a
// block's PropagateWidths depends on its own port widths only, so a block whose widths have not
// changed since a visit at the same stage that changed nothing is not visited again, and a wire
// whose two ends have not changed since it was carried across and checked is not looked at
// again. Every width, and every error with its order, is what the literal rounds gave.
#include "engine/compiler_widths.h"

#include <algorithm>
#include <deque>
#include <functional>
#include <queue>
#include <set>

namespace wiresim {

std::string PortName(const FlatDiagram& d, int block, int port, bool output) {
  const Block& b = *d.blocks[block].block;
  return d.blocks[block].name + "." + (output ? b.outputs()[port].name : b.inputs()[port].name);
}

namespace {

using Stage = WidthContext::Stage;
using MinHeap = std::priority_queue<int, std::vector<int>, std::greater<int>>;

// A block that finds its port widths inconsistent names one end; the conflict has two. Name
// the wires that brought the widths in ('K.out' (width 3) -> 'x.in') and the widths the block
// holds on its other ports, located at the first such wire.
DiagramError BlockWidthConflict(const FlatDiagram& d, const std::vector<std::vector<int>>& feed,
                                const std::vector<std::vector<int>>& out_w, size_t b,
                                const std::string& what) {
  const FlatBlock& fb = d.blocks[b];
  std::string wires, own;
  SourceLoc loc = fb.loc;
  for (size_t i = 0; i < feed[b].size(); ++i) {
    int e = feed[b][i];
    if (e < 0) continue;
    const FlatEdge& edge = d.edges[e];
    const int width = out_w[edge.src_block][edge.src_port];
    if (width == kInheritedWidth) continue;
    if (wires.empty()) loc = edge.loc;
    wires += std::string(wires.empty() ? "" : ", ") + "'" +
             PortName(d, edge.src_block, edge.src_port, true) + "' (width " +
             std::to_string(width) + ") -> '" + PortName(d, b, i, false) + "' at line " +
             std::to_string(edge.loc.line);
  }
  for (size_t j = 0; j < out_w[b].size(); ++j)
    if (out_w[b][j] != kInheritedWidth)
      own += std::string(own.empty() ? "" : ", ") + "'" + PortName(d, b, j, true) + "' has width " +
             std::to_string(out_w[b][j]);
  std::string message = "width conflict at block '" + fb.name + "' (" + fb.type + "): " + what;
  if (!wires.empty()) message += "; fed by " + wires;
  if (!own.empty()) message += "; " + own;
  return DiagramError(loc, message);
}

// A set of indices taken in increasing order, to which indices may be added while it is taken.
class IndexQueue {
 public:
  explicit IndexQueue(size_t n) : in_(n, 0) {}
  void Add(int i) {
    if (in_[i]) return;
    in_[i] = 1;
    heap_.push(i);
  }
  bool empty() const { return heap_.empty(); }
  int Take() {
    const int i = heap_.top();
    heap_.pop();
    in_[i] = 0;
    return i;
  }

 private:
  std::vector<char> in_;
  MinHeap heap_;
};

// Indices, each listed once however often it is added.
class IndexSet {
 public:
  explicit IndexSet(size_t n) : in_(n, 0) {}
  void Add(int i) {
    if (in_[i]) return;
    in_[i] = 1;
    list_.push_back(i);
  }
  // The indices, in increasing order, leaving the set empty.
  std::vector<int> TakeSorted() {
    std::vector<int> list = std::move(list_);
    list_.clear();
    for (int i : list) in_[i] = 0;
    std::sort(list.begin(), list.end());
    return list;
  }
  const std::vector<int>& list() const { return list_; }
  void Clear() {
    for (int i : list_) in_[i] = 0;
    list_.clear();
  }

 private:
  std::vector<char> in_;
  std::vector<int> list_;
};

// The widths of every port while they are propagated, with the conflicts found so far: each
// conflict is reported once and its block (or wire) left alone after it, so that one conflict
// is one error and the independent others in the diagram are still found.
class WidthSolver {
 public:
  WidthSolver(FlatDiagram& d, const std::vector<std::vector<int>>& feed, ErrorCollector* errors)
      : d_(d),
        feed_(feed),
        errors_(errors),
        n_(d.blocks.size()),
        conflicted_(n_, 0),
        unknown_of_(n_, 0),
        stale_(n_),
        partial_(n_),
        fallback_(n_),
        moved_(n_),
        sweep_(n_),
        queued_after_(n_, 0),
        wires_(d.edges.size()) {
    in_w_.resize(n_);
    out_w_.resize(n_);
    edges_of_.resize(n_);
    for (size_t b = 0; b < n_; ++b) {
      for (const InputPort& p : d.blocks[b].block->inputs()) in_w_[b].push_back(p.width);
      for (const OutputPort& p : d.blocks[b].block->outputs()) out_w_[b].push_back(p.width);
      unknown_of_[b] = Unknown(b);
      unknown_ += unknown_of_[b];
      // Nothing is known about any block yet: each is visited at every stage.
      stale_.Add(static_cast<int>(b));
      partial_.Add(static_cast<int>(b));
      fallback_.Add(static_cast<int>(b));
    }
    for (size_t k = 0; k < d.edges.size(); ++k) {
      edges_of_[d.edges[k].src_block].push_back(static_cast<int>(k));
      edges_of_[d.edges[k].dst_block].push_back(static_cast<int>(k));
    }
  }

  // Strict propagation until nothing moves, then one bolder pass, then strict again. Each
  // round resolves at least one width (a bolder pass that changes nothing ends it), so the
  // rounds are bounded by the ports.
  WidthSolveStats Solve() {
    while (true) {
      ++stats_.rounds;
      Settle();
      if (unknown_ == 0) break;
      if (BlockPass(Stage::kPartial) || EdgePass()) continue;
      if (BlockPass(Stage::kDefault) || EdgePass()) continue;
      break;
    }
    FullEdgePass();  // a final consistency check of every wire
    // An unresolved width next to a conflict says nothing new.
    if (!errors_->empty()) return stats_;
    CheckResolved();
    Store();
    return stats_;
  }

 private:
  long Unknown(size_t b) const {
    return std::count(in_w_[b].begin(), in_w_[b].end(), kInheritedWidth) +
           std::count(out_w_[b].begin(), out_w_[b].end(), kInheritedWidth);
  }

  // Block b's widths changed (`resolved` of them, if known; else counted): every stage must see
  // it again, and so must the wires at it.
  void Changed(int b, long resolved = -1) {
    if (resolved < 0) resolved = unknown_of_[b] - Unknown(b);
    unknown_of_[b] -= resolved;
    unknown_ -= resolved;
    stale_.Add(b);
    partial_.Add(b);
    fallback_.Add(b);
    moved_.Add(b);
  }

  // One wire: a width known at one end goes to the other. Returns the block whose width it
  // set, or -1.
  int SyncEdge(size_t k) {
    ++stats_.wire_visits;
    const FlatEdge& e = d_.edges[k];
    int& a = out_w_[e.src_block][e.src_port];
    int& w = in_w_[e.dst_block][e.dst_port];
    if (a != kInheritedWidth && w == kInheritedWidth) {
      w = a;
      Changed(e.dst_block, 1);
      return e.dst_block;
    }
    if (w != kInheritedWidth && a == kInheritedWidth) {
      a = w;
      Changed(e.src_block, 1);
      return e.src_block;
    }
    return -1;
  }

  bool Mismatched(size_t k) const {
    const FlatEdge& e = d_.edges[k];
    return out_w_[e.src_block][e.src_port] != in_w_[e.dst_block][e.dst_port];
  }

  void Mismatch(size_t k) {
    if (!mismatched_edges_.insert(k).second) return;
    const FlatEdge& e = d_.edges[k];
    errors_->Add(
        DiagramError(e.loc, "width mismatch: '" + PortName(d_, e.src_block, e.src_port, true) +
                                "' has width " + std::to_string(out_w_[e.src_block][e.src_port]) +
                                " but '" + PortName(d_, e.dst_block, e.dst_port, false) +
                                "' takes " + std::to_string(in_w_[e.dst_block][e.dst_port])));
  }

  // Every wire in file order: syncs what it can, reports what disagrees.
  bool FullEdgePass() {
    bool changed = false;
    for (size_t k = 0; k < d_.edges.size(); ++k) {
      if (SyncEdge(k) >= 0)
        changed = true;
      else if (Mismatched(k))
        Mismatch(k);
    }
    return changed;
  }

  // FullEdgePass after a bolder pass: only the wires at a block whose widths moved since
  // strict propagation settled (every other wire is carried across and checked), in file
  // order, with the later wires at a block that this pass changes.
  bool EdgePass() {
    for (int b : moved_.list())
      for (int k : edges_of_[b]) wires_.Add(k);
    bool changed = false;
    while (!wires_.empty()) {
      const int k = wires_.Take();
      const int other = SyncEdge(k);
      if (other >= 0) {
        changed = true;
        for (int later : edges_of_[other])
          if (later > k) wires_.Add(later);
      } else if (Mismatched(k)) {
        Mismatch(k);
      }
    }
    return changed;
  }

  // Lets block b infer widths; a conflict is collected and the block left out from then on.
  bool Infer(size_t b, Stage stage) {
    if (conflicted_[b]) return false;
    ++stats_.block_visits;
    WidthContext ctx(&in_w_[b], &out_w_[b], stage);
    try {
      d_.blocks[b].block->PropagateWidths(ctx);
    } catch (const WidthError& e) {
      conflicted_[b] = 1;
      if (ctx.changed()) Changed(static_cast<int>(b));
      errors_->Add(BlockWidthConflict(d_, feed_, out_w_, b, e.what()));
      return false;
    }
    if (ctx.changed()) Changed(static_cast<int>(b));
    return ctx.changed();
  }

  // Every block, in order, at a bolder stage; a block whose widths have not changed since it
  // changed nothing at this stage would change nothing again.
  bool BlockPass(Stage stage) {
    IndexSet& due = stage == Stage::kPartial ? partial_ : fallback_;
    bool changed = false;
    for (int b : due.TakeSorted()) {
      if (stage == Stage::kDefault) {
        // Unconnected inputs with a default read a scalar unless told otherwise.
        long defaulted = 0;
        for (size_t i = 0; i < in_w_[b].size(); ++i)
          if (feed_[b][i] < 0 && in_w_[b][i] == kInheritedWidth) {
            in_w_[b][i] = 1;
            ++defaulted;
          }
        if (defaulted > 0) {
          changed = true;
          Changed(b, defaulted);
        }
      }
      changed = Infer(b, stage) || changed;
    }
    return changed;
  }

  // Strict propagation to a fixed point with a worklist: a block is revisited only when a wire
  // changed one of its widths. (Whole passes until nothing moved took one pass per block of a
  // chain whose wires are listed backwards: minutes for 100,000 blocks, and a wrong "cannot
  // resolve" past the pass limit.) The worklist starts as a sweep over the blocks in order, of
  // which only the blocks that changed since the last fixed point and their neighbours can do
  // anything: those are swept, in order, a block changed ahead of the sweep joining it and one
  // behind it queued after it, as in a full sweep.
  void Settle() {
    for (int b : stale_.TakeSorted()) {
      sweep_.Add(b);
      for (int k : edges_of_[b]) sweep_.Add(Other(k, b));
    }
    std::deque<int> after;
    int at = -1;  // the sweep's position
    // A wire changed a width of block b: b is visited again, and so is every neighbour ahead
    // of the sweep, which a full sweep would reach (and carry the width on) before b.
    auto enqueue = [&](int b) {
      if (b > at) {
        sweep_.Add(b);
      } else if (!queued_after_[b]) {
        queued_after_[b] = 1;
        after.push_back(b);
      }
      for (int k : edges_of_[b])
        if (Other(k, b) > at) sweep_.Add(Other(k, b));
    };
    while (true) {
      int b;
      if (!sweep_.empty()) {
        b = at = sweep_.Take();
      } else if (!after.empty()) {
        b = after.front();
        after.pop_front();
        queued_after_[b] = 0;
        at = static_cast<int>(n_);
      } else {
        break;
      }
      Visit(b, enqueue);
    }
    moved_.Clear();
  }

  template <typename Enqueue>
  void Visit(int b, Enqueue& enqueue) {
    Infer(b, Stage::kStrict);
    for (int k : edges_of_[b]) {
      const int other = SyncEdge(k);
      if (other < 0) {
        if (Mismatched(k)) Mismatch(k);
        continue;
      }
      enqueue(other);
    }
  }

  int Other(int k, int b) const {
    const FlatEdge& e = d_.edges[k];
    return e.src_block == b ? e.dst_block : e.src_block;
  }

  void CheckResolved() const {
    for (size_t b = 0; b < n_; ++b) {
      for (size_t j = 0; j < out_w_[b].size(); ++j) {
        if (out_w_[b][j] != kInheritedWidth) continue;
        std::string to;
        for (const FlatEdge& e : d_.edges)
          if (e.src_block == static_cast<int>(b) && e.src_port == static_cast<int>(j))
            to = " -> '" + PortName(d_, e.dst_block, e.dst_port, false) + "'";
        throw DiagramError(d_.blocks[b].loc, "cannot resolve the width of '" +
                                                 PortName(d_, b, j, true) + "'" + to +
                                                 ": nothing connected to it fixes a width");
      }
      for (size_t i = 0; i < in_w_[b].size(); ++i) {
        if (in_w_[b][i] != kInheritedWidth) continue;
        throw DiagramError(d_.blocks[b].loc,
                           "cannot resolve the width of '" + PortName(d_, b, i, false) + "'");
      }
    }
  }

  // Checks the range of every width and writes it into the block's ports.
  void Store() {
    for (size_t b = 0; b < n_; ++b) {
      for (size_t i = 0; i < in_w_[b].size(); ++i) {
        if (in_w_[b][i] < 1 || in_w_[b][i] > 100000000)
          throw DiagramError(d_.blocks[b].loc, "input '" + PortName(d_, b, i, false) +
                                                   "' has width " + std::to_string(in_w_[b][i]) +
                                                   " (widths go from 1 to 1e8)");
        d_.blocks[b].block->mutable_inputs()[i].width = in_w_[b][i];
      }
      for (size_t j = 0; j < out_w_[b].size(); ++j) {
        if (out_w_[b][j] < 1 || out_w_[b][j] > 100000000)
          throw DiagramError(d_.blocks[b].loc, "output '" + PortName(d_, b, j, true) +
                                                   "' has width " + std::to_string(out_w_[b][j]) +
                                                   " (widths go from 1 to 1e8)");
        d_.blocks[b].block->mutable_outputs()[j].width = out_w_[b][j];
      }
    }
  }

  FlatDiagram& d_;
  const std::vector<std::vector<int>>& feed_;
  ErrorCollector* errors_;
  const size_t n_;
  std::vector<std::vector<int>> in_w_, out_w_;
  std::vector<std::vector<int>> edges_of_;  // per block, the wires at either end
  std::vector<char> conflicted_;
  std::set<size_t> mismatched_edges_;
  long unknown_ = 0;              // widths not yet resolved
  std::vector<long> unknown_of_;  // per block
  // The blocks each stage must visit: strict propagation those whose widths changed since (or
  // by) their last strict visit; the bolder stages those whose widths changed since they last
  // visited them.
  IndexSet stale_, partial_, fallback_;
  IndexSet moved_;  // blocks whose widths changed since strict propagation last settled
  // Kept between rounds, empty between uses: a round costs what it visits, not the diagram.
  IndexQueue sweep_;
  std::vector<char> queued_after_;
  IndexQueue wires_;
  WidthSolveStats stats_;
};

}  // namespace

WidthSolveStats SolveWidths(FlatDiagram& d, const std::vector<std::vector<int>>& feed,
                            ErrorCollector* errors) {
  return WidthSolver(d, feed, errors).Solve();
}

}  // namespace wiresim
