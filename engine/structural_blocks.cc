#include "engine/structural_blocks.h"

#include <algorithm>

#include "engine/block_registry.h"

namespace wiresim {

namespace {

// Copies its one input to its one output: what Inport and Outport do at run time.
class PassThrough : public Block {
 public:
  void CalcOutputs(Context& ctx) const override {
    auto u = ctx.input(0);
    std::copy(u.begin(), u.end(), ctx.output(0).begin());
  }
};

// Inport: a pass-through whose input is the subsystem's port, fed from the parent diagram.
//   (parent) -> [in] Inport [out] -> (inside)
// At the top level its input is unconnected and reads 0, or the operating point's input value
// under `wiresim linearize`.
class InportBlock : public PassThrough {
 public:
  explicit InportBlock(const BlockParams& p) {
    int width = kInheritedWidth;
    if (p.IsSet("width")) {
      width = p.Integer("width");
      if (width < 1 || width > 100000000)
        throw ParamError("width",
                         "a port width must be between 1 and 1e8, got " + std::to_string(width));
    }
    double default_value = p.IsSet("default") ? p.Scalar("default") : 0.0;
    if (p.IsSet("default")) {
      DeclareInputWithDefault("in", width, true, default_value);
    } else {
      DeclareInput("in", width, true);
    }
    DeclareOutput("out", width);
  }
};

// Outport: a pass-through whose output is the subsystem's port, read by the parent diagram.
class OutportBlock : public PassThrough {
 public:
  explicit OutportBlock(const BlockParams&) {
    DeclareInput("in");
    DeclareOutput("out");
  }
};

BlockTypeInfo SubsystemInfo() {
  BlockTypeInfo info;
  info.name = kSubsystemType;
  info.family = "Structure";
  info.description =
      "A diagram file used as a block. Its Inport and Outport blocks are its ports, named after "
      "those blocks. Its own parameters are defaults; the `parameters` mapping overrides them, "
      "each value evaluated in the parent's workspace. `file` is relative to the file naming it.";
  info.params = {
      {.name = "file",
       .kind = ParamKind::kText,
       .required = true,
       .description = "the subsystem's diagram file"},
      {.name = "parameters",
       .kind = ParamKind::kMapping,
       .description = "overrides of the subsystem's parameters, evaluated in the parent's "
                      "workspace"}};
  info.inputs = {{.name = "<Inport names>",
                  .width = "as the Inport",
                  .feedthrough = "as inside",
                  .description = "one per Inport block"}};
  info.outputs = {{.name = "<Outport names>",
                   .width = "as the Outport",
                   .description = "one per Outport block"}};
  info.structural = true;
  return info;
}

BlockTypeInfo InportInfo() {
  BlockTypeInfo info;
  info.name = kInportType;
  info.family = "Structure";
  info.description =
      "The subsystem's input of the same name. In the top-level diagram it reads 0 (or the "
      "input of `wiresim linearize`). With `default`, a subsystem input may be left "
      "unconnected and reads that value.";
  info.params = {
      {.name = "width",
       .kind = ParamKind::kInteger,
       .description = "port width (inherited when left out)"},
      {.name = "default",
       .kind = ParamKind::kScalar,
       .description = "value read when the subsystem input is left unconnected (unconnected is "
                      "an error without it)"}};
  info.outputs = {{.name = "out", .width = "width", .description = "the subsystem input's value"}};
  info.structural = true;
  info.factory = [](const BlockParams& p) { return std::make_unique<InportBlock>(p); };
  return info;
}

BlockTypeInfo OutportInfo() {
  BlockTypeInfo info;
  info.name = kOutportType;
  info.family = "Structure";
  info.description = "The subsystem's output of the same name.";
  info.inputs = {{.name = "in",
                  .width = "inherited",
                  .feedthrough = "yes",
                  .description = "the value the subsystem outputs"}};
  info.structural = true;
  info.factory = [](const BlockParams& p) { return std::make_unique<OutportBlock>(p); };
  return info;
}

}  // namespace

std::vector<BlockTypeInfo> StructuralBlockTypes() {
  std::vector<BlockTypeInfo> types;
  types.push_back(SubsystemInfo());
  types.push_back(InportInfo());
  types.push_back(OutportInfo());
  return types;
}

}  // namespace wiresim
