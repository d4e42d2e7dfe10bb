// The catalogue cannot drift from the blocks: every registered type is built with example
// parameters, and the ports it declares must be the ports its documentation (docs/blocks.md,
// `wiresim blocks`) names. A renamed port, or one documented but never declared, fails here.
#include <gtest/gtest.h>

#include <map>
#include <regex>
#include <string>
#include <vector>

#include "engine/block_registry.h"
#include "tests/block_harness.h"
#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::BlockHarness;

// Parameter texts each type is built with. A type that is absent is built with none (its
// defaults); a type with required parameters, or with ports that only some parameters declare
// (an Integrator's reset port), lists one text per variant. Add your block here.
const std::map<std::string, std::vector<std::string>>& Examples() {
  static const std::map<std::string, std::vector<std::string>> examples = {
      {"Constant", {"value: 1"}},
      {"Gain", {"gain: 2"}},
      {"Fcn", {"expr: u", "expr: u1 + u2, inputs: 2"}},
      {"TransferFcn", {"num: [1], den: [1, 1]"}},
      {"StateSpace", {"A: -1, B: 1, C: 1, D: 0"}},
      {"PadeDelay", {"delay: 1"}},
      {"TransportDelay", {"delay: 1"}},
      {"ZeroOrderHold", {"sample_time: 0.1"}},
      {"UnitDelay", {"sample_time: 0.1"}},
      {"SlidingMode", {"gain: 1"}},
      {"Lookup1D", {"breakpoints: [0, 1], table: [0, 2]"}},
      {"Lookup2D",
       {"row_breakpoints: [0, 1], column_breakpoints: [0, 1], table: [[0, 1], [2, 3]]"}},
      {"Integrator", {"", "reset: rising, external_initial: true, state_port: true"}},
      {"DiscreteTransferFcn", {"num: [1], den: [1, -0.5], sample_time: 0.1"}},
      {"DiscreteStateSpace", {"A: 0.5, B: 1, C: 1, D: 0, sample_time: 0.1"}},
      {"DiscreteIntegrator", {"sample_time: 0.1"}},
      {"DiscretePID", {"sample_time: 0.1"}},
      {"LogicalOperator", {"", "operator: NOT, inputs: 1", "operator: XOR, inputs: 3"}},
      {"MinMax", {"", "inputs: 3"}},
      // An absolute path: the harness's diagram lives in a temporary directory.
      {"FromFile", {"file: " + testing::SourceDir() + "/diagrams/examples/measured_input.csv"}},
  };
  return examples;
}

// Does documented port `doc` name declared port `name`? "in1..inN" names in1, in2, ...;
// "one per name" (a Scope's inputs) names any port.
bool Documents(const std::string& doc, const std::string& name) {
  if (doc == name || doc == "one per name") return true;
  static const std::regex numbered("([A-Za-z_]+)1\\.\\.[A-Za-z_]*N");
  std::smatch m;
  if (!std::regex_match(doc, m, numbered)) return false;
  return std::regex_match(name, std::regex(m[1].str() + "[0-9]+"));
}

// Checks one direction of one type: every declared port is documented, every documented port
// is declared by at least one example.
void CheckPorts(const std::string& type, const char* what, const std::vector<PortDoc>& docs,
                const std::vector<std::vector<std::string>>& declared_per_example) {
  std::vector<bool> doc_seen(docs.size(), false);
  for (const auto& declared : declared_per_example) {
    for (const std::string& name : declared) {
      bool found = false;
      for (size_t d = 0; d < docs.size(); ++d) {
        if (!Documents(docs[d].name, name)) continue;
        found = true;
        doc_seen[d] = true;
      }
      EXPECT_TRUE(found) << type << " declares " << what << " '" << name
                         << "', which its documentation does not name";
    }
  }
  for (size_t d = 0; d < docs.size(); ++d)
    EXPECT_TRUE(doc_seen[d]) << type << " documents " << what << " '" << docs[d].name
                             << "', which no example declares (add an example to Examples())";
}

TEST(BlockPortsTest, EveryTypeDeclaresTheDocumentedPorts) {
  int checked = 0;
  for (const BlockTypeInfo* info : BlockRegistry::Global().All()) {
    if (info->structural) continue;  // Subsystem, Inport, Outport: the compiler's own
    SCOPED_TRACE(info->name);
    auto it = Examples().find(info->name);
    std::vector<std::string> texts =
        it == Examples().end() ? std::vector<std::string>{""} : it->second;
    std::vector<std::vector<std::string>> inputs, outputs;
    for (const std::string& text : texts) {
      BlockHarness h(info->name, text);
      if (!h.ok()) continue;  // the harness has reported why
      inputs.emplace_back();
      outputs.emplace_back();
      for (const InputPort& p : h.block().inputs()) inputs.back().push_back(p.name);
      for (const OutputPort& p : h.block().outputs()) outputs.back().push_back(p.name);
    }
    CheckPorts(info->name, "input", info->inputs, inputs);
    CheckPorts(info->name, "output", info->outputs, outputs);
    ++checked;
  }
  EXPECT_GE(checked, 28);  // the version-1 catalogue alone has 28 leaf types
}

TEST(BlockPortsTest, ARenamedPortIsCaught) {
  // The check itself can fail: a Gain documented with an input "u" does not match "in".
  EXPECT_FALSE(Documents("u", "in"));
  EXPECT_TRUE(Documents("in1..inN", "in12"));
  EXPECT_FALSE(Documents("in1..inN", "out1"));
  EXPECT_FALSE(Documents("in1..inN", "in"));
}

}  // namespace
}  // namespace wiresim
