#include "engine/block.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/run_state.h"
#include "engine/value.h"

namespace wiresim {

SampleTime SampleTime::Discrete(double period_sec, double offset_sec, const std::string& param) {
  if (!std::isfinite(period_sec) || period_sec <= 0)
    throw ParamError(param,
                     "a sample time must be finite and positive, got " + FormatDouble(period_sec));
  if (!std::isfinite(offset_sec) || offset_sec < 0 || offset_sec >= period_sec)
    throw ParamError(
        param, "a sample time offset must be in [0, period), got " + FormatDouble(offset_sec));
  return {Kind::kDiscrete, period_sec, offset_sec};
}

std::string SampleTime::ToString() const {
  switch (kind) {
    case Kind::kContinuous:
      return "continuous";
    case Kind::kInherited:
      return "inherited";
    case Kind::kConstant:
      return "constant";
    case Kind::kDiscrete:
      return "discrete " + FormatDouble(period_sec) + " s" +
             (offset_sec != 0 ? " offset " + FormatDouble(offset_sec) + " s" : "");
  }
  return "?";
}

bool Context::is_major_step() const { return run_->major; }
bool Context::is_event() const { return run_->event; }
void Context::ReportEvent(const std::string& event, const std::string& detail) const {
  if (run_->report_event) run_->report_event(block_index_, event, detail);
}
double Context::rel_tol() const { return run_->rel_tol; }
double Context::abs_tol() const { return run_->abs_tol; }
bool Context::is_sample_hit() const { return rate_index_ >= 0 && run_->rate_hit[rate_index_] != 0; }

std::span<double> Context::mutable_state() const {
  if (run_->x_mutable == nullptr)
    throw std::logic_error("block states may be written only in Start and event handlers");
  return {run_->x_mutable + state_offset_, static_cast<size_t>(num_states_)};
}

void Context::RequestStop(bool failure, const std::string& message) const {
  if (run_->stop_requested) return;  // the first request wins
  run_->stop_requested = true;
  run_->stop_is_failure = failure;
  run_->stop_message = message;
  run_->stop_block = block_index_;
}

void Context::Wire(RunState* run, std::vector<const double*> inputs, std::vector<int> in_widths,
                   std::vector<double*> outputs, std::vector<int> out_widths, int state_offset,
                   int num_states, int rate_index, int block_index) {
  run_ = run;
  inputs_ = std::move(inputs);
  in_widths_ = std::move(in_widths);
  outputs_ = std::move(outputs);
  out_widths_ = std::move(out_widths);
  state_offset_ = state_offset;
  num_states_ = num_states;
  rate_index_ = rate_index;
  block_index_ = block_index;
}

void WidthContext::SetOutputWidth(int j, int width) {
  int& w = (*out_)[j];
  if (w == width) return;
  if (w != kInheritedWidth)
    throw WidthError("output " + std::to_string(j + 1) + " has width " + std::to_string(w) +
                     " but would need width " + std::to_string(width));
  w = width;
  changed_ = true;
}

void WidthContext::SetInputWidth(int i, int width) {
  int& w = (*in_)[i];
  if (w == width) return;
  if (w != kInheritedWidth)
    throw WidthError("input " + std::to_string(i + 1) + " has width " + std::to_string(w) +
                     " but would need width " + std::to_string(width));
  w = width;
  changed_ = true;
}

void Block::PropagateElementwise(WidthContext& ctx) {
  // The common width: the largest known width; width-1 inputs broadcast to it.
  int common = kInheritedWidth;
  bool all_inputs_known = true;
  for (int i = 0; i < ctx.num_inputs(); ++i) {
    int w = ctx.input_width(i);
    if (w == kInheritedWidth) {
      all_inputs_known = false;
      continue;
    }
    if (common != kInheritedWidth && w != common && w != 1 && common != 1)
      throw WidthError("inputs have widths " + std::to_string(common) + " and " +
                       std::to_string(w) + " (elementwise inputs must agree, or be scalars)");
    common = std::max(common, w);
  }
  for (int j = 0; j < ctx.num_outputs(); ++j) {
    int w = ctx.output_width(j);
    if (w == kInheritedWidth) continue;
    if (common != kInheritedWidth && common != w && common != 1)
      throw WidthError("output has width " + std::to_string(w) + " but its inputs have width " +
                       std::to_string(common));
    common = std::max(common, w);
  }
  if (common == kInheritedWidth) return;
  if (!all_inputs_known && ctx.stage() == WidthContext::Stage::kStrict && ctx.num_inputs() > 1)
    return;  // a later input could still be wider
  for (int j = 0; j < ctx.num_outputs(); ++j)
    if (ctx.output_width(j) == kInheritedWidth) ctx.SetOutputWidth(j, common);
  // Inputs fed from a loop learn their width from the output (one input: it must match).
  if (ctx.num_inputs() == 1 && ctx.input_width(0) == kInheritedWidth &&
      ctx.stage() != WidthContext::Stage::kStrict)
    ctx.SetInputWidth(0, common);
}

void Block::PropagateWidths(WidthContext& ctx) { PropagateElementwise(ctx); }

int Block::FindInput(const std::string& name) const {
  for (size_t i = 0; i < inputs_.size(); ++i)
    if (inputs_[i].name == name) return static_cast<int>(i);
  return -1;
}

int Block::FindOutput(const std::string& name) const {
  for (size_t j = 0; j < outputs_.size(); ++j)
    if (outputs_[j].name == name) return static_cast<int>(j);
  return -1;
}

int Block::DeclareInput(const std::string& name, int width, bool direct_feedthrough) {
  inputs_.push_back({name, width, direct_feedthrough, false, 0});
  return static_cast<int>(inputs_.size()) - 1;
}

int Block::DeclareInputWithDefault(const std::string& name, int width, bool direct_feedthrough,
                                   double value) {
  inputs_.push_back({name, width, direct_feedthrough, true, value});
  return static_cast<int>(inputs_.size()) - 1;
}

int Block::DeclareOutput(const std::string& name, int width) {
  outputs_.push_back({name, width});
  return static_cast<int>(outputs_.size()) - 1;
}

void Block::DeclareContinuousStates(int n, std::vector<std::string> names) {
  num_states_ = n;
  state_names_ = std::move(names);
}

}  // namespace wiresim
