#include "engine/non_finite_signal.h"

#include <cmath>
#include <vector>

#include "engine/evaluator.h"

namespace wiresim {

namespace {

// The first non-finite element of a signal, or -1.
int FirstNonFinite(std::span<const double> values) {
  for (size_t k = 0; k < values.size(); ++k)
    if (!std::isfinite(values[k])) return static_cast<int>(k);
  return -1;
}

// The input of `block` that carries a non-finite value, or -1.
int NonFiniteInput(const Evaluator& ev, int block) {
  const int inputs = static_cast<int>(ev.diagram().flat.blocks[block].block->inputs().size());
  for (int i = 0; i < inputs; ++i)
    if (FirstNonFinite(ev.input(block, i)) >= 0) return i;
  return -1;
}

}  // namespace

std::string DescribeNonFiniteInput(const Evaluator& ev, int block, int port) {
  const CompiledDiagram& cd = ev.diagram();
  const FlatBlock& sink = cd.flat.blocks[block];
  const std::string sink_port = sink.name + "." + sink.block->inputs()[port].name;
  std::span<const double> values = ev.input(block, port);
  const int element = FirstNonFinite(values);
  const double v = element >= 0 ? values[element] : 0.0;
  const std::string what = std::isnan(v) ? "NaN (not a number)" : (v > 0 ? "+inf" : "-inf");
  int sig = cd.info[block].input_signals[port];
  if (sig < 0) return "input '" + sink_port + "' is " + what;
  // Upstream while the producer's own inputs are non-finite: the origin is the first block whose
  // inputs are finite and whose output is not (each block visited once: loops end the walk).
  std::vector<char> seen(cd.flat.blocks.size(), 0);
  std::vector<std::string> through;
  int origin = cd.signals[sig].block, origin_port = cd.signals[sig].port;
  while (!seen[origin]) {
    seen[origin] = 1;
    const int in = NonFiniteInput(ev, origin);
    if (in < 0) break;
    const int up = cd.info[origin].input_signals[in];
    if (up < 0) break;
    through.push_back(cd.flat.blocks[origin].name);
    origin = cd.signals[up].block;
    origin_port = cd.signals[up].port;
  }
  const FlatBlock& fb = cd.flat.blocks[origin];
  std::string message = "block '" + fb.name + "' (" + fb.type + "): output '" +
                        fb.block->outputs()[origin_port].name + "'" +
                        (values.size() > 1 ? " element " + std::to_string(element + 1) : "") +
                        " is " + what + " (it reaches '" + sink_port + "'";
  if (!through.empty()) {
    message += " through ";
    for (size_t k = through.size(); k-- > 0;) message += "'" + through[k] + "'" + (k ? ", " : "");
  }
  return message + "); a non-finite value is never written to a CSV";
}

}  // namespace wiresim
