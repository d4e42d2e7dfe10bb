// The compiler proper: a flat diagram -> widths, layout, execution order, algebraic loops.
#include "engine/compiler.h"

#include <algorithm>
#include <functional>
#include <map>
#include <queue>
#include <set>

#include "engine/compiler_widths.h"

namespace wiresim {

std::vector<std::string> CompiledDiagram::StateNames() const {
  std::vector<std::string> names;
  for (size_t b = 0; b < flat.blocks.size(); ++b) {
    const Block& block = *flat.blocks[b].block;
    for (int k = 0; k < block.num_states(); ++k) {
      std::string local =
          k < static_cast<int>(block.state_names().size())
              ? block.state_names()[k]
              : (block.num_states() == 1 ? std::string("x")
                                         : std::string("x").append(std::to_string(k + 1)));
      names.push_back(flat.blocks[b].name + "." + local);
    }
  }
  return names;
}

namespace {

// ---- wiring checks ----

// Per block and input: the edge that feeds it, or -1. Each input fed twice is an error of its
// own (collected); the first wire stays.
std::vector<std::vector<int>> FeedingEdges(const FlatDiagram& d, ErrorCollector* errors) {
  std::vector<std::vector<int>> feed(d.blocks.size());
  for (size_t b = 0; b < d.blocks.size(); ++b)
    feed[b].assign(d.blocks[b].block->inputs().size(), -1);
  for (size_t e = 0; e < d.edges.size(); ++e) {
    const FlatEdge& edge = d.edges[e];
    int& slot = feed[edge.dst_block][edge.dst_port];
    if (slot >= 0) {
      const FlatEdge& first = d.edges[slot];
      errors->Add(DiagramError(
          edge.loc, "input '" + PortName(d, edge.dst_block, edge.dst_port, false) +
                        "' is fed twice: by '" + PortName(d, edge.src_block, edge.src_port, true) +
                        "' here and by '" + PortName(d, first.src_block, first.src_port, true) +
                        "' at line " + std::to_string(first.loc.line)));
      continue;
    }
    slot = static_cast<int>(e);
  }
  return feed;
}

void CheckUnconnected(FlatDiagram& d, const std::vector<std::vector<int>>& feed,
                      ErrorCollector* errors) {
  for (size_t b = 0; b < d.blocks.size(); ++b) {
    FlatBlock& fb = d.blocks[b];
    // A top-level Inport is the diagram's own input: it reads 0 (or linearize's input).
    if (fb.role == StructuralRole::kInport && fb.depth == 0) {
      InputPort& in = fb.block->mutable_inputs()[0];
      in.has_default = true;
      continue;
    }
    const auto& inputs = fb.block->inputs();
    for (size_t i = 0; i < inputs.size(); ++i) {
      if (feed[b][i] >= 0 || inputs[i].has_default) continue;
      if (fb.role == StructuralRole::kInport) {
        errors->Add(DiagramError(fb.parent_loc.known() ? fb.parent_loc : fb.loc,
                                 "input '" + fb.name +
                                     "' of a subsystem is not connected (give its "
                                     "Inport a 'default' to allow that)"));
        continue;
      }
      errors->Add(DiagramError(fb.loc, "input '" + fb.name + "." + inputs[i].name + "' of block '" +
                                           fb.name + "' (" + fb.type + ") is not connected"));
    }
  }
}

// ---- ordering ----

// Tarjan's strongly connected components over "output feeds a feedthrough input", iterative.
std::vector<int> StronglyConnected(const std::vector<std::vector<int>>& adj, int* count) {
  const int n = static_cast<int>(adj.size());
  std::vector<int> index(n, -1), low(n, 0), comp(n, -1), stack;
  std::vector<char> on_stack(n, 0);
  int next_index = 0, next_comp = 0;
  for (int root = 0; root < n; ++root) {
    if (index[root] >= 0) continue;
    std::vector<std::pair<int, size_t>> work{{root, 0}};
    index[root] = low[root] = next_index++;
    stack.push_back(root);
    on_stack[root] = 1;
    while (!work.empty()) {
      auto& [v, k] = work.back();
      if (k < adj[v].size()) {
        int w = adj[v][k++];
        if (index[w] < 0) {
          index[w] = low[w] = next_index++;
          stack.push_back(w);
          on_stack[w] = 1;
          work.push_back({w, 0});
        } else if (on_stack[w]) {
          low[v] = std::min(low[v], index[w]);
        }
        continue;
      }
      if (low[v] == index[v]) {
        while (true) {
          int w = stack.back();
          stack.pop_back();
          on_stack[w] = 0;
          comp[w] = next_comp;
          if (w == v) break;
        }
        ++next_comp;
      }
      int done = v;
      work.pop_back();
      if (!work.empty()) low[work.back().first] = std::min(low[work.back().first], low[done]);
    }
  }
  *count = next_comp;
  return comp;
}

// One cycle inside a component, as "a.out -> b.in1 -> b.out -> a.in", for messages.
std::string DescribeCycle(const FlatDiagram& d, const std::vector<int>& comp, int c, int start) {
  std::vector<int> path{start};
  std::vector<int> via_edge;
  std::set<int> seen{start};
  // Each block's outgoing edges, in file order: scanning every edge at every step of the walk
  // was quadratic (hours for a loop through 100,000 blocks).
  std::vector<std::vector<int>> out_edges(d.blocks.size());
  for (size_t e = 0; e < d.edges.size(); ++e)
    out_edges[d.edges[e].src_block].push_back(static_cast<int>(e));
  int v = start;
  for (int guard = 0; guard < static_cast<int>(d.blocks.size()) + 1; ++guard) {
    int next_edge = -1;
    for (int e : out_edges[v]) {
      const FlatEdge& edge = d.edges[e];
      if (comp[edge.dst_block] != c) continue;
      if (!d.blocks[edge.dst_block].block->inputs()[edge.dst_port].direct_feedthrough) continue;
      if (edge.dst_block == start || !seen.count(edge.dst_block)) {
        next_edge = static_cast<int>(e);
        if (edge.dst_block == start) break;
      }
    }
    if (next_edge < 0) break;
    via_edge.push_back(next_edge);
    v = d.edges[next_edge].dst_block;
    if (v == start) break;
    seen.insert(v);
    path.push_back(v);
  }
  // A message names the first wires of the cycle and counts the rest: a loop through 100,000
  // blocks gave a 2 MB message.
  constexpr size_t kMaxWiresNamed = 12;  // and the last one
  std::string s;
  const bool cut = via_edge.size() > kMaxWiresNamed + 1;
  for (size_t k = 0; k < via_edge.size() && (!cut || k < kMaxWiresNamed); ++k) {
    const FlatEdge& edge = d.edges[via_edge[k]];
    s += (s.empty() ? "" : " -> ") + PortName(d, edge.src_block, edge.src_port, true) + " -> " +
         PortName(d, edge.dst_block, edge.dst_port, false);
  }
  if (cut) {
    const FlatEdge& last = d.edges[via_edge.back()];  // the wire that closes the cycle
    s += " -> ... (" + std::to_string(via_edge.size() - kMaxWiresNamed - 1) + " more wires) -> " +
         PortName(d, last.src_block, last.src_port, true) + " -> " +
         PortName(d, last.dst_block, last.dst_port, false);
  }
  return s;
}

// Orders a loop's blocks and picks the outputs to guess (tear): greedily place a block whose
// in-loop feedthrough producers are all placed; when none is, place the one with the fewest
// unplaced producers and guess their outputs.
AlgebraicLoop PlanLoop(const CompiledDiagram& cd, const std::vector<int>& members,
                       const std::vector<std::vector<int>>& feed) {
  const FlatDiagram& d = cd.flat;
  std::set<int> in_loop(members.begin(), members.end());
  std::set<int> placed;
  std::set<int> guessed_signals;
  AlgebraicLoop loop;
  auto producers = [&](int b) {
    std::vector<int> p;
    const auto& inputs = d.blocks[b].block->inputs();
    for (size_t i = 0; i < inputs.size(); ++i) {
      int e = feed[b][i];
      if (e < 0 || !inputs[i].direct_feedthrough) continue;
      int src = d.edges[e].src_block;
      if (in_loop.count(src)) p.push_back(e);
    }
    return p;
  };
  while (placed.size() < members.size()) {
    int best = -1;
    size_t best_missing = SIZE_MAX;
    for (int b : members) {
      if (placed.count(b)) continue;
      size_t missing = 0;
      for (int e : producers(b)) {
        int sig = cd.info[d.edges[e].src_block].output_signals[d.edges[e].src_port];
        if (!placed.count(d.edges[e].src_block) && !guessed_signals.count(sig)) ++missing;
      }
      if (missing < best_missing) {
        best_missing = missing;
        best = b;
      }
    }
    for (int e : producers(best)) {
      int sig = cd.info[d.edges[e].src_block].output_signals[d.edges[e].src_port];
      if (!placed.count(d.edges[e].src_block) && !guessed_signals.count(sig)) {
        guessed_signals.insert(sig);
        loop.unknown_signals.push_back(sig);
        loop.size += cd.signals[sig].width;
      }
    }
    placed.insert(best);
    loop.order.push_back(best);
  }
  return loop;
}

void Schedule(CompiledDiagram& cd, const std::vector<std::vector<int>>& feed) {
  const FlatDiagram& d = cd.flat;
  const int n = static_cast<int>(d.blocks.size());
  std::vector<std::vector<int>> adj(n);
  for (const FlatEdge& e : d.edges)
    if (d.blocks[e.dst_block].block->inputs()[e.dst_port].direct_feedthrough)
      adj[e.src_block].push_back(e.dst_block);
  int ncomp = 0;
  std::vector<int> comp = StronglyConnected(adj, &ncomp);
  std::vector<std::vector<int>> members(ncomp);
  for (int b = 0; b < n; ++b) members[comp[b]].push_back(b);
  // Kahn's algorithm over components, smallest first block first, for a stable order.
  std::vector<std::set<int>> succ(ncomp);
  std::vector<int> indegree(ncomp, 0);
  for (int v = 0; v < n; ++v)
    for (int w : adj[v])
      if (comp[v] != comp[w] && succ[comp[v]].insert(comp[w]).second) ++indegree[comp[w]];
  std::priority_queue<std::pair<int, int>, std::vector<std::pair<int, int>>, std::greater<>> ready;
  for (int c = 0; c < ncomp; ++c)
    if (indegree[c] == 0) ready.push({members[c].front(), c});
  while (!ready.empty()) {
    int c = ready.top().second;
    ready.pop();
    const std::vector<int>& m = members[c];
    bool self_loop = std::find(adj[m[0]].begin(), adj[m[0]].end(), m[0]) != adj[m[0]].end();
    if (m.size() == 1 && !self_loop) {
      cd.schedule.push_back({m[0], -1});
    } else {
      if (cd.settings().algebraic_loops == LoopPolicy::kError) {
        throw DiagramError(d.blocks[m[0]].loc,
                           "algebraic loop through " + std::to_string(m.size()) + " block" +
                               (m.size() > 1 ? "s" : "") + ": " + DescribeCycle(d, comp, c, m[0]) +
                               " (every block on it has direct feedthrough; set "
                               "'algebraic_loops: solve' or put a block with state on the loop)");
      }
      // PlanLoop is quadratic in the loop's blocks, and the loop's Newton solve keeps a dense
      // Jacobian of its unknowns: bound both, rather than run for hours or out of memory.
      constexpr size_t kMaxLoopBlocks = 10000;
      constexpr int kMaxLoopUnknowns = 1000;
      if (m.size() > kMaxLoopBlocks)
        throw DiagramError(d.blocks[m[0]].loc,
                           "algebraic loop through " + std::to_string(m.size()) +
                               " blocks (at most " + std::to_string(kMaxLoopBlocks) +
                               " are solved; put a block with state on the loop)");
      cd.loops.push_back(PlanLoop(cd, m, feed));
      if (cd.loops.back().size > kMaxLoopUnknowns)
        throw DiagramError(d.blocks[m[0]].loc,
                           "algebraic loop with " + std::to_string(cd.loops.back().size) +
                               " unknowns (at most " + std::to_string(kMaxLoopUnknowns) +
                               " are solved; put a block with state on the loop)");
      cd.schedule.push_back({-1, static_cast<int>(cd.loops.size()) - 1});
    }
    for (int s : succ[c])
      if (--indegree[s] == 0) ready.push({members[s].front(), s});
  }
}

// ---- sample times ----

void ResolveSampleTimes(CompiledDiagram& cd, const std::vector<std::vector<int>>& feed) {
  const FlatDiagram& d = cd.flat;
  // By (period, offset): a linear scan of the rates was quadratic in distinct rates.
  std::map<std::pair<double, double>, int> rate_index;
  auto rate_of = [&](const SampleTime& st) {
    auto [it, is_new] = rate_index.emplace(std::make_pair(st.period_sec, st.offset_sec),
                                           static_cast<int>(cd.rates.size()));
    if (is_new) cd.rates.push_back(st);
    return it->second;
  };
  for (size_t b = 0; b < d.blocks.size(); ++b) {
    const SampleTime& st = d.blocks[b].block->sample_time();
    cd.info[b].resolved = st;
    if (st.kind == SampleTime::Kind::kDiscrete) cd.info[b].rate_index = rate_of(st);
  }
  auto resolve = [&](int b, bool in_loop) {
    CompiledBlock& info = cd.info[b];
    const Block& block = *d.blocks[b].block;
    if (block.sample_time().kind != SampleTime::Kind::kInherited) return;
    // A top-level Inport is the diagram's input from outside (linearization): never constant.
    const bool root_input = d.blocks[b].role == StructuralRole::kInport && d.blocks[b].depth == 0;
    if (block.num_states() > 0 || in_loop || root_input) {
      info.resolved = SampleTime::Continuous();
      return;
    }
    bool all_constant = true;
    int common_rate = -2;  // -2: none seen; -1: mixed or continuous
    for (size_t i = 0; i < block.inputs().size(); ++i) {
      int e = feed[b][i];
      if (e < 0) continue;  // a default: constant
      const SampleTime& src = cd.info[d.edges[e].src_block].resolved;
      if (src.kind == SampleTime::Kind::kConstant) continue;
      all_constant = false;
      if (src.kind == SampleTime::Kind::kDiscrete) {
        int r = rate_of(src);
        common_rate = (common_rate == -2 || common_rate == r) ? r : -1;
      } else {
        common_rate = -1;
      }
    }
    if (all_constant) {
      info.resolved = SampleTime::Constant();
    } else if (common_rate >= 0) {
      info.resolved = cd.rates[common_rate];
    } else {
      info.resolved = SampleTime::Continuous();
    }
  };
  for (const ScheduleItem& item : cd.schedule) {
    if (item.block >= 0) {
      resolve(item.block, false);
    } else {
      for (int b : cd.loops[item.loop].order) resolve(b, true);
    }
  }
}

}  // namespace

std::unique_ptr<CompiledDiagram> CompileFlat(FlatDiagram flat, CompileStats* stats) {
  auto cd = std::make_unique<CompiledDiagram>();
  cd->flat = std::move(flat);
  FlatDiagram& d = cd->flat;
  // The wiring's and the widths' errors are independent of each other's (up to 20 reported);
  // anything after them needs a diagram whose every input has one wire of a known width.
  ErrorCollector errors;
  std::vector<std::vector<int>> feed;
  try {
    feed = FeedingEdges(d, &errors);
    CheckUnconnected(d, feed, &errors);
    errors.ThrowIfAny();
    const WidthSolveStats widths = SolveWidths(d, feed, &errors);
    if (stats != nullptr) stats->widths = widths;
    errors.ThrowIfAny();
  } catch (const DiagramErrors&) {
    throw;
  } catch (const DiagramError& e) {
    errors.Fatal(e);
  }

  const size_t n = d.blocks.size();
  cd->info.resize(n);
  for (size_t b = 0; b < n; ++b) {
    Block& block = *d.blocks[b].block;
    try {
      block.Setup();
    } catch (const ParamError& e) {
      throw DiagramError(d.blocks[b].loc, "block '" + d.blocks[b].name + "' (" + d.blocks[b].type +
                                              "): parameter '" + e.param() + "': " + e.what());
    } catch (const WidthError& e) {
      throw DiagramError(d.blocks[b].loc, "block '" + d.blocks[b].name + "' (" + d.blocks[b].type +
                                              "): " + e.what());
    }
    CompiledBlock& info = cd->info[b];
    info.state_offset = cd->num_states;
    info.zc_offset = cd->num_zero_crossings;
    // Each width is at most 1e8, but their sums are ints too, and allocated whole: bound the
    // totals (a diagram of ten 1e8-wide Inports overflowed nothing yet asked for 8 GB).
    constexpr long kMaxTotal = 100000000;
    long signals = cd->signal_buffer_size;
    for (const OutputPort& p : block.outputs()) signals += p.width;
    if (signals > kMaxTotal ||
        static_cast<long>(cd->num_states) + block.num_states() > kMaxTotal / 10)
      throw DiagramError(d.blocks[b].loc,
                         "block '" + d.blocks[b].name + "': the diagram's signals would have " +
                             "more than 1e8 elements, or its states more than 1e7");
    cd->num_states += block.num_states();
    cd->num_zero_crossings += block.num_zero_crossings();
    for (const OutputPort& p : block.outputs()) {
      info.output_signals.push_back(static_cast<int>(cd->signals.size()));
      cd->signals.push_back({static_cast<int>(b), static_cast<int>(info.output_signals.size()) - 1,
                             p.width, cd->signal_buffer_size});
      cd->signal_buffer_size += p.width;
    }
    if (d.blocks[b].role == StructuralRole::kInport && d.blocks[b].depth == 0)
      cd->root_inports.push_back(static_cast<int>(b));
    if (d.blocks[b].role == StructuralRole::kOutport && d.blocks[b].depth == 0)
      cd->root_outports.push_back(static_cast<int>(b));
  }
  for (size_t b = 0; b < n; ++b) {
    CompiledBlock& info = cd->info[b];
    const auto& inputs = d.blocks[b].block->inputs();
    for (size_t i = 0; i < inputs.size(); ++i) {
      int e = feed[b][i];
      info.input_widths.push_back(inputs[i].width);
      if (e >= 0) {
        info.input_signals.push_back(
            cd->info[d.edges[e].src_block].output_signals[d.edges[e].src_port]);
        info.default_offsets.push_back(-1);
      } else {
        info.input_signals.push_back(-1);
        info.default_offsets.push_back(static_cast<int>(cd->defaults.size()));
        cd->defaults.insert(cd->defaults.end(), inputs[i].width, inputs[i].default_value);
      }
    }
  }
  Schedule(*cd, feed);
  ResolveSampleTimes(*cd, feed);
  return cd;
}

std::unique_ptr<CompiledDiagram> CompileDiagramFile(const std::string& path,
                                                    const CompileOptions& options) {
  return CompileFlat(FlattenDiagram(path, options));
}

}  // namespace wiresim
