#include "engine/rebind.h"

#include <algorithm>
#include <set>

namespace wiresim {

namespace {

bool SameValue(const YNode& a, const YNode& b) {
  if (a.is_scalar() != b.is_scalar() || a.is_sequence() != b.is_sequence() ||
      a.is_mapping() != b.is_mapping() || a.is_null() != b.is_null())
    return false;
  if (a.is_scalar()) return a.scalar() == b.scalar() && a.quoted() == b.quoted();
  if (a.items().size() != b.items().size() || a.keys().size() != b.keys().size()) return false;
  for (size_t k = 0; k < a.keys().size(); ++k)
    if (!SameValue(a.keys()[k], b.keys()[k])) return false;
  for (size_t k = 0; k < a.items().size(); ++k)
    if (!SameValue(a.items()[k], b.items()[k])) return false;
  return true;
}

bool SameSampleTime(const SampleTime& a, const SampleTime& b) {
  return a.kind == b.kind && a.period_sec == b.period_sec && a.offset_sec == b.offset_sec;
}

// Gives `fresh` the compiled widths of `old`'s ports; false when a declared width differs.
bool TakeWidths(const FlatBlock& old, Block& fresh) {
  const Block& ob = *old.block;
  if (fresh.inputs().size() != ob.inputs().size() || fresh.outputs().size() != ob.outputs().size())
    return false;
  for (size_t i = 0; i < ob.inputs().size(); ++i) {
    InputPort& in = fresh.mutable_inputs()[i];
    const InputPort& was = ob.inputs()[i];
    if (in.name != was.name || (in.width != kInheritedWidth && in.width != was.width)) return false;
    in.width = was.width;
    // The compiler lets a top-level Inport's input read a default (the diagram's own input).
    if (old.role == StructuralRole::kInport && old.depth == 0) in.has_default = true;
    if (in.direct_feedthrough != was.direct_feedthrough || in.has_default != was.has_default)
      return false;
  }
  for (size_t j = 0; j < ob.outputs().size(); ++j) {
    OutputPort& out = fresh.mutable_outputs()[j];
    const OutputPort& was = ob.outputs()[j];
    if (out.name != was.name || (out.width != kInheritedWidth && out.width != was.width))
      return false;
    out.width = was.width;
  }
  return true;
}

// The block's width rule accepts the compiled widths as they are.
bool AcceptsWidths(Block& fresh) {
  std::vector<int> in, out;
  for (const InputPort& p : fresh.inputs()) in.push_back(p.width);
  for (const OutputPort& p : fresh.outputs()) out.push_back(p.width);
  const std::vector<int> in0 = in, out0 = out;
  WidthContext ctx(&in, &out, WidthContext::Stage::kStrict);
  fresh.PropagateWidths(ctx);
  return in == in0 && out == out0;
}

}  // namespace

bool SameStructure(const CompiledDiagram& cd, int b, Block& fresh) {
  const FlatBlock& old = cd.flat.blocks[b];
  const Block& ob = *old.block;
  try {
    if (!TakeWidths(old, fresh) || !AcceptsWidths(fresh)) return false;
    fresh.Setup();
  } catch (const std::exception&) {
    return false;  // a full compile reports it, with its own message
  }
  return fresh.num_states() == ob.num_states() && fresh.state_names() == ob.state_names() &&
         fresh.num_zero_crossings() == ob.num_zero_crossings() &&
         SameSampleTime(fresh.sample_time(), ob.sample_time()) &&
         fresh.record_decimation() == ob.record_decimation() &&
         fresh.keeps_history() == ob.keeps_history();
}

RebindableDiagram::RebindableDiagram(std::string path, CompileOptions options)
    : path_(std::move(path)), options_(std::move(options)) {}

CompiledDiagram& RebindableDiagram::Bind(const std::vector<ValueOverride>& overrides) {
  if (cd_ != nullptr && TryRebind(overrides)) {
    ++rebinds_;
    return *cd_;
  }
  CompileOptions o = options_;
  o.overrides = overrides;
  std::unique_ptr<CompiledDiagram> fresh = CompileDiagramFile(path_, o);
  cd_ = std::move(fresh);
  current_ = overrides;
  index_.clear();
  for (size_t b = 0; b < cd_->flat.blocks.size(); ++b)
    index_[cd_->flat.blocks[b].name] = static_cast<int>(b);
  ++compiles_;
  return *cd_;
}

// Re-binds in place, or returns false with cd_ untouched (a full compile then decides, and words
// any error exactly as it would for a first compile).
bool RebindableDiagram::TryRebind(const std::vector<ValueOverride>& overrides) {
  if (overrides.size() != current_.size()) return false;
  std::set<std::string> varying;
  for (size_t k = 0; k < overrides.size(); ++k) {
    if (overrides[k].name != current_[k].name) return false;
    if (!SameValue(overrides[k].value, current_[k].value)) varying.insert(overrides[k].name);
  }
  if (varying.empty()) return true;
  CompileOptions o = options_;
  o.overrides = overrides;
  o.varying = &varying;
  FlatDiagram part;
  try {
    part = FlattenDiagram(path_, o);
  } catch (const std::exception&) {
    return false;  // StructuralChange, or a value a full compile must word
  }
  if (part.settings.algebraic_loops != cd_->settings().algebraic_loops) return false;
  std::vector<int> targets;
  for (FlatBlock& fb : part.blocks) {
    auto it = index_.find(fb.name);
    if (it == index_.end() || cd_->flat.blocks[it->second].type != fb.type ||
        !SameStructure(*cd_, it->second, *fb.block))
      return false;
    targets.push_back(it->second);
  }
  for (size_t k = 0; k < targets.size(); ++k) {
    const int b = targets[k];
    const CompiledBlock& info = cd_->info[b];
    const Block& fresh = *part.blocks[k].block;
    // Unconnected inputs read their defaults from the diagram's buffer.
    for (size_t i = 0; i < fresh.inputs().size(); ++i)
      if (info.default_offsets[i] >= 0)
        std::fill_n(cd_->defaults.begin() + info.default_offsets[i], fresh.inputs()[i].width,
                    fresh.inputs()[i].default_value);
    cd_->flat.blocks[b].block = std::move(part.blocks[k].block);
  }
  cd_->flat.settings = part.settings;
  cd_->flat.parameters = std::move(part.parameters);
  // A re-instantiated block may read another data file (FromFile's `file` swept): the diagram
  // lists every file its blocks were made from, so a sweep's inputs.sha256 can hold it.
  for (std::string& f : part.files_read)
    if (std::find(cd_->flat.files_read.begin(), cd_->flat.files_read.end(), f) ==
        cd_->flat.files_read.end())
      cd_->flat.files_read.push_back(std::move(f));
  current_ = overrides;
  return true;
}

}  // namespace wiresim
