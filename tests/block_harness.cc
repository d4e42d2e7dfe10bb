#include "tests/block_harness.h"

#include <gtest/gtest.h>

#include <fstream>

#include "engine/compiler.h"
#include "tests/test_util.h"

namespace wiresim::testing {

namespace {

// Builds the one block of a one-block diagram through the compiler's parameter path.
std::unique_ptr<Block> Build(const std::string& type, const std::string& params,
                             const std::string& workspace, std::string* error) {
  std::string dir = TempDir();
  std::string path = dir + "/test.yaml";
  std::ofstream(path) << "wiresim: 1\n"
                      << (workspace.empty() ? "" : "parameters: {" + workspace + "}\n")
                      << "blocks:\n  b: {type: " << type << (params.empty() ? "" : ", " + params)
                      << "}\nconnections: []\n";
  try {
    FlatDiagram flat = FlattenDiagram(path, {});
    if (flat.blocks.size() != 1 || flat.blocks[0].block == nullptr) {
      *error = "'" + type + "' did not give one leaf block";
      return nullptr;
    }
    return std::move(flat.blocks[0].block);
  } catch (const DiagramError& e) {
    std::string msg = e.Formatted();
    for (size_t pos; (pos = msg.find(dir + "/")) != std::string::npos;)
      msg.erase(pos, dir.size() + 1);
    *error = msg;
    return nullptr;
  }
}

}  // namespace

BlockHarness::BlockHarness(const std::string& type, const std::string& params,
                           const std::string& workspace) {
  std::string error;
  block_ = Build(type, params, workspace, &error);
  if (!block_) ADD_FAILURE() << type << " {" << params << "}: " << error;
  run_.rate_hit.assign(1, 0);
}

std::string BlockHarness::BuildError(const std::string& type, const std::string& params,
                                     const std::string& workspace) {
  std::string error;
  Build(type, params, workspace, &error);
  return error;
}

std::string BlockHarness::SetInputWidths(const std::vector<int>& widths, bool expect_error) {
  if (!block_) return "no block";
  std::vector<int> in, out;
  for (const InputPort& p : block_->inputs()) in.push_back(p.width);
  for (const OutputPort& p : block_->outputs()) out.push_back(p.width);
  if (widths.size() != in.size()) {
    ADD_FAILURE() << "the block has " << in.size() << " inputs, " << widths.size() << " widths";
    return "input count";
  }
  for (size_t i = 0; i < in.size(); ++i)
    if (widths[i] != kInheritedWidth) in[i] = widths[i];
  try {
    for (auto stage : {WidthContext::Stage::kStrict, WidthContext::Stage::kPartial,
                       WidthContext::Stage::kDefault}) {
      for (int pass = 0; pass < 10; ++pass) {
        WidthContext ctx(&in, &out, stage);
        block_->PropagateWidths(ctx);
        if (!ctx.changed()) break;
      }
    }
  } catch (const WidthError& e) {
    if (!expect_error) ADD_FAILURE() << "width error: " << e.what();
    return e.what();
  }
  for (size_t i = 0; i < in.size(); ++i) {
    if (in[i] == kInheritedWidth) in[i] = 1;  // the compiler gives an unconnected input one
    block_->mutable_inputs()[i].width = in[i];
  }
  for (size_t j = 0; j < out.size(); ++j) {
    if (out[j] == kInheritedWidth) {
      ADD_FAILURE() << "output " << j + 1 << " still has no width";
      return "unresolved";
    }
    block_->mutable_outputs()[j].width = out[j];
  }
  block_->Setup();
  Wire();
  if (expect_error) ADD_FAILURE() << "expected a width error";
  return "";
}

void BlockHarness::Wire() {
  std::vector<const double*> in_ptrs;
  std::vector<int> in_widths, out_widths;
  std::vector<double*> out_ptrs;
  inputs_.clear();
  outputs_.clear();
  for (const InputPort& p : block_->inputs())
    inputs_.emplace_back(static_cast<size_t>(p.width), p.has_default ? p.default_value : 0.0);
  for (const OutputPort& p : block_->outputs()) outputs_.emplace_back(static_cast<size_t>(p.width));
  for (auto& v : inputs_) {
    in_ptrs.push_back(v.data());
    in_widths.push_back(static_cast<int>(v.size()));
  }
  for (auto& v : outputs_) {
    out_ptrs.push_back(v.data());
    out_widths.push_back(static_cast<int>(v.size()));
  }
  x_.assign(static_cast<size_t>(block_->num_states()), 0.0);
  xdot_.assign(x_.size(), 0.0);
  const int rate = block_->sample_time().kind == SampleTime::Kind::kDiscrete ? 0 : -1;
  ctx_.Wire(&run_, in_ptrs, in_widths, out_ptrs, out_widths, 0, block_->num_states(), rate, 0);
  NewRunData();
}

void BlockHarness::NewRunData() {
  data_ = block_->NewRunData();
  ctx_.SetRunData(data_.get());
}

void BlockHarness::Start(double t0) {
  run_.time = t0;
  run_.x = x_.data();
  run_.x_mutable = x_.data();
  run_.major = true;
  NewRunData();
  block_->Start(ctx_);
  run_.x_mutable = nullptr;
  Major();
}

void BlockHarness::SetInput(int i, const std::vector<double>& values) {
  std::vector<double>& in = inputs_.at(static_cast<size_t>(i));
  if (values.size() != in.size()) {
    ADD_FAILURE() << "input " << i + 1 << " has width " << in.size() << ", got " << values.size()
                  << " values";
    return;
  }
  in = values;  // same size: the data pointer wired into the context stays valid
}

void BlockHarness::SetInput(const std::string& name, const std::vector<double>& values) {
  int i = block_->FindInput(name);
  if (i < 0) {
    ADD_FAILURE() << "no input '" << name << "'";
    return;
  }
  SetInput(i, values);
}

bool BlockHarness::Major() {
  run_.x = x_.data();
  run_.major = true;
  bool changed = block_->UpdateModes(ctx_);
  block_->CalcOutputs(ctx_);
  return changed;
}

void BlockHarness::Minor() {
  run_.x = x_.data();
  run_.major = false;
  block_->CalcOutputs(ctx_);
}

std::vector<double> BlockHarness::Derivatives() {
  run_.x = x_.data();
  run_.xdot = xdot_.data();
  block_->CalcDerivatives(ctx_);
  run_.xdot = nullptr;
  return xdot_;
}

std::vector<double> BlockHarness::ZeroCrossings() {
  run_.x = x_.data();
  std::vector<double> g(static_cast<size_t>(block_->num_zero_crossings()));
  block_->CalcZeroCrossings(ctx_, g);
  return g;
}

void BlockHarness::Cross(const std::vector<int>& directions) {
  if (directions.size() != static_cast<size_t>(block_->num_zero_crossings()))
    ADD_FAILURE() << "the block has " << block_->num_zero_crossings() << " ZC functions, got "
                  << directions.size() << " directions";
  run_.x = x_.data();
  run_.x_mutable = x_.data();
  run_.major = true;
  block_->HandleZeroCrossing(ctx_, directions);
  run_.x_mutable = nullptr;
  Major();
}

void BlockHarness::SampleHit() {
  run_.x = x_.data();
  run_.major = true;
  run_.rate_hit[0] = 1;
  block_->OnSampleHit(ctx_);
  block_->UpdateModes(ctx_);
  block_->CalcOutputs(ctx_);
  block_->UpdateDiscrete(ctx_);
  run_.rate_hit[0] = 0;
}

void BlockHarness::CompleteMajorStep() {
  run_.x = x_.data();
  block_->CompleteMajorStep(ctx_);
}

double BlockHarness::NextTimeEvent() const { return block_->NextTimeEvent(ctx_); }

}  // namespace wiresim::testing
