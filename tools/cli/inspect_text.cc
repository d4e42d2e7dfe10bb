// `wiresim check`'s report and `wiresim graph`'s DOT, built from a compiled diagram.
#include "tools/cli/inspect_text.h"

#include <map>
#include <sstream>

#include "engine/compiler.h"
#include "engine/recorder.h"
#include "engine/value.h"

namespace wiresim::cli {

namespace {

// A DOT string literal: `text` between double quotes with every quote, backslash and line
// break escaped, so that no name (a diagram's `name:` is free text) can close the string and
// inject nodes or attributes (Graphviz's image= and shapefile= read local files), nor use
// Graphviz's own label escapes (\N, \G, \l).
std::string Dot(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r' || c == '\0') {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out + '"';
}

std::string Widths(const CompiledDiagram& cd, int b) {
  const Block& block = *cd.flat.blocks[b].block;
  std::ostringstream s;
  s << "in(";
  for (size_t i = 0; i < block.inputs().size(); ++i)
    s << (i ? "," : "") << block.inputs()[i].name << ":" << block.inputs()[i].width;
  s << ") out(";
  for (size_t j = 0; j < block.outputs().size(); ++j)
    s << (j ? "," : "") << block.outputs()[j].name << ":" << block.outputs()[j].width;
  s << ")";
  return s.str();
}

void PrintBlockLine(std::ostream& out, const CompiledDiagram& cd, int b, int position,
                    const std::string& note) {
  const FlatBlock& fb = cd.flat.blocks[b];
  const Block& block = *fb.block;
  out << "  " << position << ". " << fb.name << " (" << fb.type << ")  " << Widths(cd, b) << "  "
      << cd.info[b].resolved.ToString();
  if (block.num_states() > 0) out << "  states " << block.num_states();
  if (block.num_zero_crossings() > 0) out << "  zero crossings " << block.num_zero_crossings();
  out << note << "\n";
}

}  // namespace

void ValidateForInspection(const CompiledDiagram& cd) {
  ValidateSettings(cd.settings(), cd.settings().loc);
  Recorder::CheckScopeNames(cd);  // as `run` would refuse them
}

std::string CheckReport(const CompiledDiagram& cd, const std::string& diagram) {
  std::ostringstream out;
  const SimulationSettings& s = cd.settings();
  out << "diagram " << cd.flat.name << " (" << diagram << "): " << cd.flat.blocks.size()
      << " blocks, " << cd.flat.edges.size() << " connections\n";
  out << "simulation: " << SolverName(s.solver) << " from " << FormatDouble(s.start_time) << " to "
      << FormatDouble(s.stop_time) << " s, output every " << FormatDouble(s.output_interval)
      << " s\n";
  out << "execution order:\n";
  int position = 1;
  for (const ScheduleItem& item : cd.schedule) {
    if (item.block >= 0) {
      PrintBlockLine(out, cd, item.block, position++, "");
      continue;
    }
    const AlgebraicLoop& loop = cd.loops[item.loop];
    out << "  -- algebraic loop, solved by Newton on " << loop.size << " unknown"
        << (loop.size == 1 ? "" : "s") << ":\n";
    for (int b : loop.order) PrintBlockLine(out, cd, b, position++, "  [loop]");
  }
  std::vector<std::string> names = cd.StateNames();
  out << "continuous states: " << names.size() << "\n";
  for (const std::string& n : names) out << "  " << n << "\n";
  out << "zero-crossing functions: " << cd.num_zero_crossings << "\n";
  out << "sample times:";
  if (cd.rates.empty()) out << " continuous only";
  for (const SampleTime& r : cd.rates) out << " [" << r.ToString() << "]";
  out << "\nalgebraic loops: " << cd.loops.size() << "\n";
  return out.str();
}

std::string DiagramDot(const CompiledDiagram& compiled) {
  const CompiledDiagram* cd = &compiled;
  std::ostringstream dot;
  dot << "digraph " << Dot(cd->flat.name)
      << " {\n  rankdir=LR;\n  node [shape=box, fontname=\"Helvetica\"];\n";
  // Blocks in an algebraic loop are drawn red: marked once, not searched per block (a loop
  // through 100,000 blocks made the search quadratic).
  std::vector<char> looped(cd->flat.blocks.size(), 0);
  for (const AlgebraicLoop& l : cd->loops)
    for (int m : l.order) looped[m] = 1;
  // Blocks grouped by the subsystem that holds them.
  std::map<std::string, std::vector<int>> by_parent;
  for (size_t b = 0; b < cd->flat.blocks.size(); ++b) {
    const std::string& name = cd->flat.blocks[b].name;
    size_t dot_pos = name.rfind('.');
    by_parent[dot_pos == std::string::npos ? "" : name.substr(0, dot_pos)].push_back(
        static_cast<int>(b));
  }
  int cluster = 0;
  for (const auto& [parent, blocks] : by_parent) {
    std::string indent = "  ";
    if (!parent.empty()) {
      dot << "  subgraph cluster_" << cluster++ << " {\n    label=" << Dot(parent) << ";\n";
      indent = "    ";
    }
    for (int b : blocks) {
      const FlatBlock& fb = cd->flat.blocks[b];
      const bool in_loop = looped[b] != 0;
      dot << indent << Dot(fb.name) << " [label=" << Dot(fb.name + "\n" + fb.type)
          << (in_loop ? ", color=red" : "") << "];\n";
    }
    if (!parent.empty()) dot << "  }\n";
  }
  for (const FlatEdge& e : cd->flat.edges) {
    const Block& src = *cd->flat.blocks[e.src_block].block;
    const Block& dst = *cd->flat.blocks[e.dst_block].block;
    std::string label = src.outputs()[e.src_port].name + " -> " + dst.inputs()[e.dst_port].name;
    int w = src.outputs()[e.src_port].width;
    if (w > 1) label += " [" + std::to_string(w) + "]";
    dot << "  " << Dot(cd->flat.blocks[e.src_block].name) << " -> "
        << Dot(cd->flat.blocks[e.dst_block].name) << " [label=" << Dot(label) << "];\n";
  }
  dot << "}\n";
  return dot.str();
}

}  // namespace wiresim::cli
