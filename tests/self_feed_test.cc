// A block whose output feeds its own input (issue 8, defect 3). The engine rule: a block never
// reads a buffer it is writing; its self-fed inputs read a copy taken before it computes, so
// the algebraic loop around it is solved like any other (and one with no solution fails).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <optional>

#include "engine/block_registry.h"
#include "engine/compiler.h"
#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::RunYaml;
using testing::Scope;

// y = f(c, y) with c a Clock: `s` is a two-input block fed by the clock and by itself.
std::string SelfFed(const std::string& block) {
  return "wiresim: 1\nsimulation: {stop_time: 2}\nblocks:\n"
         "  c: {type: Clock}\n"
         "  s: " +
         block +
         "\n"
         "  scope: {type: Scope, inputs: [y]}\n"
         "connections:\n"
         "  - c -> s.in1\n"
         "  - s -> s.in2, scope.y\n";
}

TEST(SelfFed, SumPlusMinusGivesHalfTheTime) {
  // y = t - y: y = t / 2.
  auto r = RunYaml(SelfFed("{type: Sum, signs: \"+-\"}"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const auto& s = Scope(r);
  for (double t : {0.5, 1.0, 2.0}) EXPECT_NEAR(s.At("y", t), t / 2, 1e-9) << t;
}

TEST(SelfFed, ProductTimesDivideGivesTheSquareRoot) {
  // y = (t + 1) / y, with c = t + 1 here: y = sqrt(t + 1) (the positive root, from the warm
  // start at the Product's initial output of 1... or Newton's first iterate).
  std::string yaml = R"(wiresim: 1
simulation: {stop_time: 2}
blocks:
  c: {type: Ramp, initial: 1, slope: 1}
  s: {type: Product, ops: "*/"}
  scope: {type: Scope, inputs: [y]}
connections:
  - c -> s.in1
  - s -> s.in2, scope.y
)";
  auto r = RunYaml(yaml);
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const auto& s = Scope(r);
  for (double t : {0.5, 1.0, 2.0}) EXPECT_NEAR(std::abs(s.At("y", t)), std::sqrt(t + 1), 1e-9);
}

TEST(SelfFed, OnePlusItselfHasNoSolutionAndFailsTheRun) {
  std::string yaml = R"(wiresim: 1
blocks:
  one: {type: Constant, value: 1}
  s: {type: Sum, signs: "++"}
  scope: {type: Scope, inputs: [y]}
connections:
  - one -> s.in1
  - s -> s.in2, scope.y
)";
  auto r = RunYaml(yaml);
  EXPECT_EQ(r.exit_status, 1) << "y = 1 + y has no solution; got a run that succeeded";
  EXPECT_NE(r.error.find("algebraic loop"), std::string::npos) << r.error;
}

// ---- every registered type, fed by itself ----
//
// For each type with inputs and outputs, and each of its inputs in turn: output 1 feeds that
// input directly (the others read a Clock), against the same loop closed through a unit Gain,
// which no block can alias. Both runs must agree: the same exit status, and the same values.
// A type whose ports cannot be wired this way (widths, required parameters that have no
// generic value) is skipped; the test records why.

// A value for a required parameter that has no default, by kind ("" when none is generic).
std::string GenericValue(const ParamSpec& spec) {
  switch (spec.kind) {
    case ParamKind::kScalar:
    case ParamKind::kInteger:
    case ParamKind::kNumeric:
      return "1";
    case ParamKind::kVector:
      return "[1]";
    case ParamKind::kMatrix:
      return "[[1]]";
    default:
      return "";
  }
}

struct Ports {
  std::vector<std::string> inputs, outputs;
};

// The block entry for `type` with every required parameter given, or "" when one cannot be.
std::string BlockEntry(const BlockTypeInfo& info) {
  std::string entry = "{type: " + info.name;
  for (const ParamSpec& spec : info.params) {
    if (!spec.required) continue;
    std::string value = GenericValue(spec);
    if (value.empty()) return "";
    entry += ", " + spec.name + ": " + value;
  }
  // A switching block in a loop with no solution (u = t - sgn(u) for 0 < t < 1) chatters
  // between frozen modes until the zero-crossing limit, differently along two equivalent
  // paths; evaluated directly, the loop is a plain equation that Newton solves or rejects.
  if (info.FindParam("zero_crossing") != nullptr) entry += ", zero_crossing: false";
  return entry + "}";
}

// The ports of one instance, found by flattening a diagram that holds only it.
std::optional<Ports> PortsOf(const std::string& entry) {
  std::string dir = testing::TempDir();
  std::ofstream(dir + "/ports.yaml") << "wiresim: 1\nblocks:\n  s: " << entry << "\n";
  try {
    FlatDiagram flat = FlattenDiagram(dir + "/ports.yaml", {});
    Ports p;
    for (const InputPort& in : flat.blocks[0].block->inputs()) p.inputs.push_back(in.name);
    for (const OutputPort& out : flat.blocks[0].block->outputs()) p.outputs.push_back(out.name);
    return p;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// Output 1 of `s` feeds input `fed` (through `through`, "" for directly); the other inputs
// read the clock; a scope records output 1.
std::string LoopDiagram(const std::string& entry, const Ports& p, size_t fed,
                        const std::string& through) {
  std::string y = "s." + p.outputs[0];
  std::string yaml =
      "wiresim: 1\nsimulation: {stop_time: 1}\nblocks:\n  c: {type: Clock}\n  s: " + entry +
      "\n  scope: {type: Scope, inputs: [y]}\n";
  if (!through.empty()) yaml += "  g: " + through + "\n";
  yaml += "connections:\n";
  std::string loop_back = through.empty() ? y : "g";
  if (!through.empty()) yaml += "  - " + y + " -> g\n";
  yaml += "  - " + y + " -> scope.y\n";
  yaml += "  - " + loop_back + " -> s." + p.inputs[fed] + "\n";
  for (size_t i = 0; i < p.inputs.size(); ++i)
    if (i != fed) yaml += "  - c -> s." + p.inputs[i] + "\n";
  return yaml;
}

class EveryTypeSelfFed : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryTypeSelfFed, AgreesWithTheSameLoopThroughAUnitGain) {
  const BlockTypeInfo* info = BlockRegistry::Global().Find(GetParam());
  ASSERT_NE(info, nullptr);
  std::string entry = BlockEntry(*info);
  if (info->structural || entry.empty()) GTEST_SKIP() << "no generic instance";
  std::optional<Ports> ports = PortsOf(entry);
  if (!ports || ports->inputs.empty() || ports->outputs.empty())
    GTEST_SKIP() << "no input or no output";
  int compared = 0;
  for (size_t fed = 0; fed < ports->inputs.size(); ++fed) {
    auto reference = RunYaml(LoopDiagram(entry, *ports, fed, "{type: Gain, gain: 1}"));
    if (reference.exit_status == 2) continue;  // widths do not allow this loop
    auto direct = RunYaml(LoopDiagram(entry, *ports, fed, ""));
    const std::string what = info->name + " input " + ports->inputs[fed];
    ASSERT_EQ(direct.exit_status, reference.exit_status)
        << what << ": direct: " << direct.error << "\nthrough a gain: " << reference.error;
    ++compared;
    if (reference.exit_status != 0) continue;  // no solution either way: they agree
    const auto& a = Scope(direct).rows;
    const auto& b = Scope(reference).rows;
    ASSERT_EQ(a.size(), b.size()) << what;
    for (size_t k = 0; k < a.size(); ++k)
      for (size_t c = 0; c < a[k].size(); ++c)
        ASSERT_NEAR(a[k][c], b[k][c], 1e-6 * (1 + std::abs(b[k][c])))
            << what << ", row " << k << ", column " << c;
  }
  if (compared == 0) GTEST_SKIP() << "its widths allow no self-fed loop";
}

std::vector<std::string> RegisteredTypes() {
  std::vector<std::string> names;
  for (const BlockTypeInfo* info : BlockRegistry::Global().All()) names.push_back(info->name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryTypeSelfFed, ::testing::ValuesIn(RegisteredTypes()),
                         [](const auto& param) { return param.param; });

}  // namespace
}  // namespace wiresim
