// A diagram after compilation: flat, widths fixed, sorted, loops found. Ready to simulate.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/block.h"
#include "engine/diagnostics.h"
#include "engine/settings.h"
#include "engine/value.h"

namespace wiresim {

// A wire of the flattened diagram: one output feeding one input.
struct FlatEdge {
  int src_block, src_port;
  int dst_block, dst_port;
  SourceLoc loc;  // of the connection string
};

enum class StructuralRole { kNone, kInport, kOutport };

struct FlatBlock {
  std::string name;  // dotted: "plant.motor"
  std::string type;
  SourceLoc loc;
  std::unique_ptr<Block> block;
  StructuralRole role = StructuralRole::kNone;
  int depth = 0;         // 0: the top-level diagram
  SourceLoc parent_loc;  // the Subsystem block that instantiated this block's file
};

// The result of flattening: every leaf block and every wire, before widths and ordering.
struct FlatDiagram {
  std::string name;
  std::string path;
  // What the record of a run (run_record.h) says about how the diagram was made: every
  // diagram file read, in the order first read, and the top-level workspace as evaluated.
  std::vector<std::string> files_read;
  std::vector<std::pair<std::string, Value>> parameters;
  std::vector<FlatBlock> blocks;
  std::vector<FlatEdge> edges;
  SimulationSettings settings;
};

// An algebraic loop: blocks evaluated in `order`, with the outputs in `unknowns` guessed and
// solved for by Newton's method.
struct AlgebraicLoop {
  std::vector<int> order;
  std::vector<int> unknown_signals;
  int size = 0;  // total width of the unknowns
};

struct Signal {
  int block, port;
  int width;
  int offset;  // into the signal buffer
};

struct CompiledBlock {
  std::vector<int> input_signals;  // per input: a signal index, or -1 (unconnected, default)
  std::vector<int> input_widths;
  std::vector<int> output_signals;
  std::vector<int> default_offsets;  // per input: offset into the defaults buffer, or -1
  int state_offset = 0;
  int zc_offset = 0;
  int rate_index = -1;  // discrete blocks: index into CompiledDiagram::rates
  SampleTime resolved;  // inherited resolved: constant, discrete or continuous
};

// One entry of the execution order: a block, or a whole algebraic loop.
struct ScheduleItem {
  int block = -1;
  int loop = -1;
};

struct CompiledDiagram {
  FlatDiagram flat;
  std::vector<CompiledBlock> info;  // parallel to flat.blocks
  std::vector<Signal> signals;
  int signal_buffer_size = 0;
  std::vector<double> defaults;  // values read by unconnected inputs (root Inports among them)
  std::vector<ScheduleItem> schedule;
  std::vector<AlgebraicLoop> loops;
  std::vector<SampleTime> rates;  // distinct discrete rates
  int num_states = 0;
  int num_zero_crossings = 0;
  std::vector<int> root_inports, root_outports;  // block indices, in declaration order

  const SimulationSettings& settings() const { return flat.settings; }
  SimulationSettings& mutable_settings() { return flat.settings; }
  std::vector<std::string> StateNames() const;
};

}  // namespace wiresim
