// The compiler: ordering, loop detection, width propagation, subsystems, and every bad input of
// issue 2 reported as FILE:LINE:COL: error: ... with the location of what is wrong.
#include <gtest/gtest.h>

#include <fstream>

#include "engine/compiler.h"
#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::CompileError;

// Expects a located error: the message starts with "test.yaml:LINE:COL: error:" (or another
// file) and contains `needle`.
void ExpectError(const std::string& yaml, const std::string& location, const std::string& needle,
                 const std::map<std::string, std::string>& extra = {}) {
  std::string err = CompileError(yaml, extra);
  ASSERT_FALSE(err.empty()) << "expected an error containing '" << needle << "'";
  // A full FILE:LINE:COL is followed by ": error: "; a shorter prefix by ':'.
  int colons = static_cast<int>(std::count(location.begin(), location.end(), ':'));
  EXPECT_EQ(err.rfind(location + (colons == 2 ? ": error: " : ":"), 0), 0u) << err;
  EXPECT_NE(err.find(needle), std::string::npos) << err;
}

std::unique_ptr<CompiledDiagram> Compile(const std::string& yaml,
                                         const std::map<std::string, std::string>& extra = {}) {
  std::string dir = testing::TempDir();
  for (const auto& [name, text] : extra) std::ofstream(dir + "/" + name) << text;
  std::ofstream(dir + "/d.yaml") << yaml;
  return CompileDiagramFile(dir + "/d.yaml");
}

std::vector<std::string> Order(const CompiledDiagram& cd) {
  std::vector<std::string> names;
  for (const ScheduleItem& item : cd.schedule) {
    if (item.block >= 0) {
      names.push_back(cd.flat.blocks[item.block].name);
    } else {
      for (int b : cd.loops[item.loop].order) names.push_back("loop:" + cd.flat.blocks[b].name);
    }
  }
  return names;
}

size_t Pos(const std::vector<std::string>& v, const std::string& name) {
  return std::find(v.begin(), v.end(), name) - v.begin();
}

TEST(CompilerOrder, FeedthroughChainIsSortedWhateverTheFileOrder) {
  auto cd = Compile(R"(wiresim: 1
blocks:
  scope: {type: Scope, inputs: 1}
  k2: {type: Gain, gain: 3}
  k1: {type: Gain, gain: 2}
  src: {type: Constant, value: 1}
connections:
  - k2 -> scope.in1
  - k1 -> k2
  - src -> k1
)");
  auto order = Order(*cd);
  EXPECT_LT(Pos(order, "src"), Pos(order, "k1"));
  EXPECT_LT(Pos(order, "k1"), Pos(order, "k2"));
  EXPECT_EQ(cd->loops.size(), 0u);
}

TEST(CompilerOrder, IntegratorBreaksAFeedbackLoop) {
  auto cd = Compile(R"(wiresim: 1
blocks:
  k: {type: Gain, gain: -1}
  x: {type: Integrator, initial: 1}
connections:
  - x -> k
  - k -> x
)");
  EXPECT_EQ(cd->loops.size(), 0u);
  auto order = Order(*cd);
  EXPECT_LT(Pos(order, "x"), Pos(order, "k"));  // the integrator's output needs no input
  EXPECT_EQ(cd->num_states, 1);
}

TEST(CompilerOrder, NoFalseLoopThroughASubsystem) {
  // Inside the subsystem, out1 depends on in1 only and in2 feeds a state: block-level sorting
  // of the subsystem would see a loop through it; port-level (flattened) sorting does not.
  std::string sub = R"(wiresim: 1
blocks:
  a: {type: Inport}
  b: {type: Inport}
  k: {type: Gain, gain: 2}
  x: {type: Integrator}
  y1: {type: Outport}
  y2: {type: Outport}
connections:
  - a -> k
  - k -> y1
  - b -> x
  - x -> y2
)";
  auto cd = Compile(R"(wiresim: 1
blocks:
  s: {type: Subsystem, file: sub.yaml}
  c: {type: Constant, value: 1}
connections:
  - c -> s.a
  - s.y1 -> s.b
)",
                    {{"sub.yaml", sub}});
  EXPECT_EQ(cd->loops.size(), 0u);
}

// sum = 1 - 0.5 * sum: a loop through two direct-feedthrough blocks (with the error policy,
// `sum` is on line 5).
const std::string kSumGainBlocks = R"(blocks:
  c: {type: Constant, value: 1}
  sum: {type: Sum, signs: "+-"}
  k: {type: Gain, gain: 0.5}
connections:
  - c -> sum.in1
  - sum -> k
  - k -> sum.in2
)";
const std::string kSumGainLoop = "wiresim: 1\n" + kSumGainBlocks;
const std::string kSumGainLoopAsError =
    "wiresim: 1\nsimulation: {algebraic_loops: error}\n" + kSumGainBlocks;

TEST(CompilerLoops, DirectFeedthroughCycleIsFoundAndPlanned) {
  auto cd = Compile(kSumGainLoop);
  ASSERT_EQ(cd->loops.size(), 1u);
  EXPECT_EQ(cd->loops[0].order.size(), 2u);
  EXPECT_EQ(cd->loops[0].size, 1);  // one scalar unknown tears the loop
}

TEST(CompilerLoops, ErrorPolicyNamesTheBlocksOfTheLoop) {
  ExpectError(kSumGainLoopAsError, "test.yaml:5:3", "algebraic loop");
  std::string err = CompileError(kSumGainLoopAsError);
  EXPECT_NE(err.find("sum.out -> k.in"), std::string::npos) << err;
  EXPECT_NE(err.find("k.out -> sum.in2"), std::string::npos) << err;
}

TEST(CompilerWidths, PropagateThroughGainsAndMux) {
  auto cd = Compile(R"(wiresim: 1
blocks:
  c: {type: Constant, value: [1, 2, 3]}
  k: {type: Gain, gain: 2}
  m: {type: Gain, gain: [[1, 0, 0], [0, 1, 1]]}
  mux: {type: Mux, inputs: 2}
  one: {type: Constant, value: 5}
  scope: {type: Scope, inputs: [v]}
connections:
  - c -> k
  - k -> m
  - m -> mux.in1
  - one -> mux.in2
  - mux -> scope.v
)");
  const auto& blocks = cd->flat.blocks;
  for (const FlatBlock& fb : blocks) {
    if (fb.name == "k") {
      EXPECT_EQ(fb.block->outputs()[0].width, 3);
    }
    if (fb.name == "m") {
      EXPECT_EQ(fb.block->outputs()[0].width, 2);
    }
    if (fb.name == "mux") {
      EXPECT_EQ(fb.block->outputs()[0].width, 3);
    }
    if (fb.name == "scope") {
      EXPECT_EQ(fb.block->inputs()[0].width, 3);
    }
  }
}

TEST(CompilerWidths, LoopOfInheritedWidthsDefaultsToScalar) {
  // A harmonic oscillator from inherited-width blocks only: the integrators' scalar initial
  // states make it scalar.
  auto cd = Compile(R"(wiresim: 1
blocks:
  x: {type: Integrator, initial: 1}
  v: {type: Integrator}
  k: {type: Gain, gain: -1}
connections:
  - v -> x
  - x -> k
  - k -> v
)");
  EXPECT_EQ(cd->num_states, 2);
}

TEST(CompilerWidths, VectorInitialStateGivesVectorIntegrator) {
  auto cd = Compile(R"(wiresim: 1
blocks:
  x: {type: Integrator, initial: [1, 2, 3]}
  k: {type: Gain, gain: -1}
connections:
  - x -> k
  - k -> x
)");
  EXPECT_EQ(cd->num_states, 3);
}

// A subsystem whose gain K2 is derived from its parameter K: overrides of K must reach K2.
const char kGainSubsystem[] = R"(wiresim: 1
parameters:
  K: 2
  K2: K * 10
blocks:
  u: {type: Inport}
  g: {type: Gain, gain: K2}
  y: {type: Outport}
connections:
  - u -> g
  - g -> y
)";

TEST(CompilerSubsystems, FlattenWithPrefixesAndScopedOverrides) {
  const std::string sub = kGainSubsystem;
  auto r = testing::RunYaml(R"(wiresim: 1
parameters:
  a: 3
simulation: {stop_time: 1, output_interval: 0.5}
blocks:
  c: {type: Constant, value: 1}
  s1: {type: Subsystem, file: sub.yaml}
  s2: {type: Subsystem, file: sub.yaml, parameters: {K: a + 1}}
  scope: {type: Scope, inputs: [y1, y2]}
connections:
  - c -> s1.u, s2.u
  - s1.y -> scope.y1
  - s2 -> scope.y2
)",
                            {}, {{"sub.yaml", sub}});
  ASSERT_EQ(r.exit_status, 0) << r.error;
  EXPECT_EQ(r.scopes["scope"].At("y1", 1), 20);  // K2 = 2 * 10
  EXPECT_EQ(r.scopes["scope"].At("y2", 1), 40);  // K = a + 1 in the parent's workspace
}

// ---- bad input: each error located at what is wrong ----

TEST(CompilerErrors, MalformedYaml) {
  ExpectError("wiresim: 1\nblocks:\n  a: {type: Gain, gain: [1, 2}\n", "test.yaml:3",
              "malformed YAML");
}

TEST(CompilerErrors, UnknownTopLevelKey) {
  ExpectError("wiresim: 1\nblocks: {}\nconnexions: []\n", "test.yaml:3:1",
              "unknown key 'connexions'");
}

TEST(CompilerErrors, UnknownSimulationKey) {
  ExpectError("wiresim: 1\nsimulation:\n  stop: 3\nblocks: {}\n", "test.yaml:3:3",
              "unknown key 'stop'");
}

TEST(CompilerErrors, DuplicateKey) {
  ExpectError("wiresim: 1\nparameters:\n  a: 1\n  a: 2\nblocks: {}\n", "test.yaml:4:3",
              "duplicate key 'a'");
}

TEST(CompilerErrors, DuplicateBlockName) {
  ExpectError("wiresim: 1\nblocks:\n  k: {type: Gain, gain: 1}\n  k: {type: Gain, gain: 2}\n",
              "test.yaml:4:3", "duplicate key 'k'");
}

TEST(CompilerErrors, UnknownBlockTypeSuggestsNearest) {
  ExpectError("wiresim: 1\nblocks:\n  k: {type: Gian, gain: 1}\n", "test.yaml:3:13",
              "did you mean 'Gain'?");
}

TEST(CompilerErrors, UnknownParameterListsAccepted) {
  ExpectError("wiresim: 1\nblocks:\n  pid: {type: PID, Kp: 1}\n", "test.yaml:3:20",
              "unknown parameter 'Kp' for PID (known: P, I, D, N");
}

TEST(CompilerErrors, WrongKindOfValue) {
  ExpectError("wiresim: 1\nblocks:\n  s: {type: Step, time: [1, 2]}\n", "test.yaml:3:25",
              "expected a scalar, got a vector of 2");
  ExpectError("wiresim: 1\nblocks:\n  s: {type: Integrator, initial: {a: 1}}\n", "test.yaml:3",
              "parameter 'initial'");
}

TEST(CompilerErrors, MatrixOfTheWrongShape) {
  ExpectError("wiresim: 1\nblocks:\n  g: {type: Gain, gain: [[1, 2], [3]]}\n", "test.yaml:3:34",
              "row 2 has 1 elements");
}

TEST(CompilerErrors, UndefinedNameInExpression) {
  ExpectError("wiresim: 1\nparameters:\n  a: 2\nblocks:\n  k: {type: Gain, gain: a * bee}\n",
              "test.yaml:5:29", "undefined name 'bee'");
}

TEST(CompilerErrors, DivisionByZeroIsNotFinite) {
  ExpectError("wiresim: 1\nparameters:\n  z: 0\n  p: 1 / z\nblocks: {}\n", "test.yaml:4:6",
              "infinite");
}

TEST(CompilerErrors, ConnectionThatDoesNotParse) {
  ExpectError("wiresim: 1\nblocks:\n  k: {type: Gain, gain: 1}\nconnections:\n  - k => k\n",
              "test.yaml:5:5", "cannot parse connection");
}

TEST(CompilerErrors, UnknownBlockInConnection) {
  ExpectError("wiresim: 1\nblocks:\n  k: {type: Gain, gain: 1}\nconnections:\n  - kk -> k\n",
              "test.yaml:5:5", "unknown block 'kk'");
}

TEST(CompilerErrors, UnknownPortInConnection) {
  ExpectError(
      "wiresim: 1\nblocks:\n  k: {type: Gain, gain: 1}\n  c: {type: Constant, value: 1}\n"
      "connections:\n  - c -> k.input\n",
      "test.yaml:6:5", "has no input 'input' (inputs: in)");
}

TEST(CompilerErrors, InputFedTwice) {
  ExpectError(
      "wiresim: 1\nblocks:\n  k: {type: Gain, gain: 1}\n  c: {type: Constant, value: 1}\n"
      "connections:\n  - c -> k\n  - c -> k.in\n",
      "test.yaml:7:5", "is fed twice");
}

TEST(CompilerErrors, UnconnectedInput) {
  ExpectError("wiresim: 1\nblocks:\n  k: {type: Gain, gain: 1}\n", "test.yaml:3:3",
              "input 'k.in' of block 'k' (Gain) is not connected");
}

TEST(CompilerErrors, WidthsThatDisagree) {
  ExpectError(
      "wiresim: 1\nblocks:\n  c: {type: Constant, value: [1, 2]}\n"
      "  g: {type: Gain, gain: [[1, 2, 3]]}\nconnections:\n  - c -> g\n",
      "test.yaml:6:5", "fed by 'c.out' (width 2) -> 'g.in'");
}

TEST(CompilerErrors, SubsystemThatIncludesItself) {
  std::string a = "wiresim: 1\nblocks:\n  b: {type: Subsystem, file: b.yaml}\n";
  std::string b = "wiresim: 1\nblocks:\n  a: {type: Subsystem, file: test.yaml}\n";
  ExpectError(a, "b.yaml:3:30", "includes itself", {{"b.yaml", b}});
}

TEST(CompilerErrors, MissingFile) {
  ExpectError("wiresim: 1\nblocks:\n  s: {type: Subsystem, file: nowhere.yaml}\n", "test.yaml:3:30",
              "cannot open file");
}

TEST(CompilerErrors, InvalidSampleTime) {
  ExpectError(
      "wiresim: 1\nblocks:\n  z: {type: UnitDelay, sample_time: -1}\n"
      "  c: {type: Constant, value: 1}\nconnections:\n  - c -> z\n",
      "test.yaml:3:37", "sample time");
}

TEST(CompilerErrors, SubsystemOverrideOfUnknownParameter) {
  std::string sub = "wiresim: 1\nparameters:\n  K: 1\nblocks:\n  u: {type: Inport}\n";
  ExpectError("wiresim: 1\nblocks:\n  s: {type: Subsystem, file: sub.yaml, parameters: {Q: 2}}\n",
              "test.yaml:3:53", "has no parameter 'Q' (its parameters: K)", {{"sub.yaml", sub}});
}

TEST(CompilerErrors, MissingVersion) { ExpectError("blocks: {}\n", "test.yaml:1:1", "wiresim: 1"); }

TEST(CompilerSet, OverridesASubsystemsWorkspaceParameter) {
  const std::string sub = kGainSubsystem;
  std::string top = R"(wiresim: 1
simulation: {stop_time: 1, output_interval: 1}
blocks:
  c: {type: Constant, value: 1}
  s: {type: Subsystem, file: sub.yaml, parameters: {K: 3}}
  scope: {type: Scope, inputs: [y]}
connections:
  - c -> s.u
  - s -> scope.y
)";
  // --set s.K beats the parent's override; K2 is re-evaluated from it inside the subsystem.
  auto r = testing::RunYaml(top, {"s.K=5"}, {{"sub.yaml", sub}});
  ASSERT_EQ(r.exit_status, 0) << r.error;
  EXPECT_EQ(r.scopes["scope"].At("y", 0), 50);
  auto inner = testing::RunYaml(top, {"s.g.gain=7"}, {{"sub.yaml", sub}});
  ASSERT_EQ(inner.exit_status, 0) << inner.error;
  EXPECT_EQ(inner.scopes["scope"].At("y", 0), 7);
  auto bad = testing::RunYaml(top, {"s.Q=1"}, {{"sub.yaml", sub}});
  EXPECT_EQ(bad.exit_status, 2);
  EXPECT_NE(bad.error.find("has no parameter 'Q'"), std::string::npos) << bad.error;
}

TEST(CompilerSet, OverridesWorkspaceAndBlockParameters) {
  std::string yaml = R"(wiresim: 1
parameters:
  a: 2
  b: a * 3
simulation: {stop_time: 1, output_interval: 1}
blocks:
  c: {type: Constant, value: b}
  k: {type: Gain, gain: 1}
  scope: {type: Scope, inputs: [y]}
connections:
  - c -> k
  - k -> scope.y
)";
  auto r = testing::RunYaml(yaml, {"a=5", "k.gain=10"});
  ASSERT_EQ(r.exit_status, 0) << r.error;
  EXPECT_EQ(r.scopes["scope"].At("y", 0), 150);  // b = 5 * 3, times 10
  auto bad = testing::RunYaml(yaml, {"nope=1"});
  EXPECT_EQ(bad.exit_status, 2);
  EXPECT_NE(bad.error.find("has no parameter 'nope'"), std::string::npos) << bad.error;
  auto bad_block = testing::RunYaml(yaml, {"kk.gain=1"});
  EXPECT_EQ(bad_block.exit_status, 2);
  EXPECT_NE(bad_block.error.find("no block 'kk'"), std::string::npos) << bad_block.error;
  auto bad_param = testing::RunYaml(yaml, {"k.gian=1"});
  EXPECT_EQ(bad_param.exit_status, 2);
  EXPECT_NE(bad_param.error.find("unknown parameter 'gian'"), std::string::npos) << bad_param.error;
}

}  // namespace
}  // namespace wiresim
