// The discrete linear blocks of blocks.md version 2: DiscreteStateSpace and
// DiscreteTransferFcn, each at its own sample time (hits at k * sample_time).
//
//   x(k+1) = A x(k) + B u(k),  y(k) = C x(k) + D u(k)
//
// At a hit the output is computed from the state of that hit and the input of that instant,
// then held until the next hit; after every block's outputs at the hit the state moves on
// (UpdateDiscrete), so a block fed by its own output through a delay sees the hit's value.
#include <algorithm>
#include <memory>
#include <string>

#include <Eigen/Dense>

#include "blocks/kit.h"
#include "blocks/linear_realization.h"
#include "engine/block.h"
#include "engine/block_registry.h"
#include "engine/params.h"
#include "engine/value.h"

namespace wiresim {
namespace {

using ConstVecMap = Eigen::Map<const Eigen::VectorXd>;
using VecMap = Eigen::Map<Eigen::VectorXd>;

//   in (width m; feedthrough iff D != 0) -> [ A B C D at sample_time ] -> out (width p)
class DiscreteLinearBlock : public Block {
 public:
  DiscreteLinearBlock(const BlockParams& p, LinearRealization sys, Eigen::VectorXd initial)
      : sys_(std::move(sys)), initial_(std::move(initial)) {
    feedthrough_ = (sys_.D.array() != 0).any();
    DeclareInput("in", static_cast<int>(sys_.D.cols()), feedthrough_);
    DeclareOutput("out", static_cast<int>(sys_.D.rows()));
    DeclareSampleTime(SampleTime::Discrete(p.Scalar("sample_time"), 0, "sample_time"));
  }

  // The widths are fixed by the matrices; the compiler checks what is connected.
  void PropagateWidths(WidthContext& /*ctx*/) override {}

  // Before the first hit (a start between hits) the output is C x(0).
  std::unique_ptr<BlockRunData> NewRunData() const override { return std::make_unique<Run>(); }

  void Start(Context& ctx) const override {
    Run& r = ctx.data<Run>();
    r.x = initial_;
    r.held = sys_.C * r.x;
  }

  void CalcOutputs(Context& ctx) const override {
    Run& r = ctx.data<Run>();
    if (ctx.is_sample_hit()) {
      r.held.noalias() = sys_.C * r.x;
      if (feedthrough_) r.held.noalias() += sys_.D * Input(ctx);
    }
    VecMap(ctx.output(0).data(), r.held.size()) = r.held;
  }

  void UpdateDiscrete(Context& ctx) const override {
    Run& r = ctx.data<Run>();
    Eigen::VectorXd next = sys_.A * r.x;
    next.noalias() += sys_.B * Input(ctx);
    r.x = std::move(next);
  }

 private:
  struct Run : BlockRunData {
    Eigen::VectorXd x, held;  // the discrete state; the output held between hits
  };

  static ConstVecMap Input(const Context& ctx) {
    return ConstVecMap(ctx.input(0).data(), static_cast<Eigen::Index>(ctx.input(0).size()));
  }

  LinearRealization sys_;
  Eigen::VectorXd initial_;
  bool feedthrough_ = false;
};

std::unique_ptr<Block> MakeDiscreteStateSpace(const BlockParams& p) {
  LinearRealization sys = ReadStateSpace(p);
  Eigen::VectorXd x0 = StateSpaceInitial(p, static_cast<int>(sys.A.rows()));
  return std::make_unique<DiscreteLinearBlock>(p, std::move(sys), std::move(x0));
}

std::unique_ptr<Block> MakeDiscreteTransferFcn(const BlockParams& p) {
  LinearRealization sys = RealizeTransferFunction(p.Vector("num"), p.Vector("den"), "num", "den");
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(sys.A.rows());
  return std::make_unique<DiscreteLinearBlock>(p, std::move(sys), std::move(x0));
}

BlockTypeInfo DiscreteStateSpaceInfo() {
  return kit::Describe(
      {.name = "DiscreteStateSpace",
       .family = "Discrete",
       .description =
           "x(k+1) = A x(k) + B u(k), y(k) = C x(k) + D u(k) at the hits k*sample_time, the "
           "output held between hits. Shapes as StateSpace: A n x n, B n x m, C p x n, D p x m "
           "(D: 0 means zeros). The input is direct feedthrough when D has a nonzero entry. "
           "`initial` is x(0).",
       .params = kit::Params({StateSpaceParams(), {kit::SampleTimeParam()}}),
       .inputs = {{.name = "in",
                   .width = "m (columns of B)",
                   .feedthrough = "when D != 0",
                   .description = "u"}},
       .outputs = {{.name = "out",
                    .width = "p (rows of C)",
                    .description = "y, held between hits"}}},
      MakeDiscreteStateSpace);
}

BlockTypeInfo DiscreteTransferFcnInfo() {
  return kit::Describe(
      {.name = "DiscreteTransferFcn",
       .family = "Discrete",
       .description =
           "A single-input single-output transfer function num(z)/den(z), coefficients in "
           "descending powers of z, at the hits k*sample_time, the output held between hits. It "
           "must be proper (deg num <= deg den); the state starts at zero; the input is direct "
           "feedthrough only when deg num = deg den. Realised like TransferFcn (controllable "
           "canonical form, balanced).",
       .params = {{.name = "num",
                   .kind = ParamKind::kVector,
                   .required = true,
                   .description = "numerator coefficients, descending powers of z"},
                  {.name = "den",
                   .kind = ParamKind::kVector,
                   .required = true,
                   .description = "denominator coefficients, descending powers of z; the first "
                                  "must not be zero"},
                  kit::SampleTimeParam()},
       .inputs = {{.name = "in",
                   .width = "1",
                   .feedthrough = "when deg num = deg den",
                   .description = "u"}},
       .outputs = {{.name = "out",
                    .width = "1",
                    .description = "y, with Y(z) = num(z)/den(z) U(z)"}}},
      MakeDiscreteTransferFcn);
}

}  // namespace

WIRESIM_REGISTER_BLOCK(DiscreteStateSpaceInfo);
WIRESIM_REGISTER_BLOCK(DiscreteTransferFcnInfo);

}  // namespace wiresim
