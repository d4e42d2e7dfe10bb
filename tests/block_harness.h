// A harness that runs one registered block without a diagram's solver, as Drake's FixValue/Eval
// and bdsim's direct calls do: build it from a parameter text, fix its input widths, set its
// inputs, time and states, and call the block's own functions one by one.
//
//   BlockHarness h("Saturation", "upper: 1, lower: -1");   // parameters as in a diagram
//   h.SetInputWidths({3});                                   // then PropagateWidths + Setup
//   h.Start(0);                                              // Start + a major output pass
//   h.SetInput(0, {0.5, 2, -3});
//   h.Major();                                               // UpdateModes, then CalcOutputs
//   EXPECT_EQ(h.Output(0), (std::vector<double>{0.5, 1, -1}));
//   h.ZeroCrossings();  h.Derivatives();  h.Cross({...});  h.Minor();  h.SampleHit();
//
// The block is built by the compiler's own parameter path (a one-block diagram file), so its
// defaults, shape checks and errors are those a diagram gets; BuildError() returns that error.
// Calls follow the engine's protocol (engine/block.h): states are writable in Start and Cross
// only; Minor() computes outputs with the modes frozen.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/block.h"
#include "engine/run_state.h"

namespace wiresim::testing {

class BlockHarness {
 public:
  // `params`: the items of the block's mapping, e.g. "upper: 1, lower: [-1, -2]"; `workspace`:
  // the items of the diagram's `parameters:` mapping. A bad parameter fails the current test.
  explicit BlockHarness(const std::string& type, const std::string& params = "",
                        const std::string& workspace = "");

  // The compiler's located error for this block and parameter text ("" when it builds), with
  // the file named "test.yaml".
  static std::string BuildError(const std::string& type, const std::string& params = "",
                                const std::string& workspace = "");

  Block& block() { return *block_; }
  bool ok() const { return block_ != nullptr; }

  // Fixes the input widths (kInheritedWidth leaves one to the block), runs the block's width
  // propagation through the compiler's stages, then Setup(), and wires the buffers. Returns the
  // WidthError's text, or "" (a conflict also fails the test unless `expect_error`).
  std::string SetInputWidths(const std::vector<int>& widths, bool expect_error = false);

  // Start at time t0: Start() with writable states, then a major output pass.
  void Start(double t0 = 0);
  void SetTime(double t) { run_.time = t; }
  double time() const { return run_.time; }
  void SetInput(int i, const std::vector<double>& values);
  void SetInput(const std::string& name, const std::vector<double>& values);
  void SetState(const std::vector<double>& x) { x_ = x; }
  const std::vector<double>& state() const { return x_; }

  // A major output pass (UpdateModes, then CalcOutputs); returns whether a mode changed.
  bool Major();
  // A minor evaluation: CalcOutputs with the modes frozen.
  void Minor();
  std::vector<double> Output(int j = 0) const { return outputs_.at(static_cast<size_t>(j)); }
  double OutputScalar(int j = 0) const { return outputs_.at(static_cast<size_t>(j)).at(0); }
  // CalcDerivatives at the current inputs and states (after an output pass).
  std::vector<double> Derivatives();
  std::vector<double> ZeroCrossings();
  // A located crossing: HandleZeroCrossing(directions) with writable states, then Major().
  void Cross(const std::vector<int>& directions);
  // A sample hit of a discrete block: OnSampleHit, CalcOutputs, UpdateDiscrete.
  void SampleHit();
  void CompleteMajorStep();
  double NextTimeEvent() const;

  bool stop_requested() const { return run_.stop_requested; }

 private:
  void Wire();

  void NewRunData();  // as the engine does for each run

  std::unique_ptr<Block> block_;
  RunState run_;
  std::unique_ptr<BlockRunData> data_;
  Context ctx_;
  std::vector<std::vector<double>> inputs_, outputs_;
  std::vector<double> x_, xdot_;
};

}  // namespace wiresim::testing
