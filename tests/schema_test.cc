// `wiresim schema`: the committed schemas are the command's own output, the schema's simulation
// keys are the engine's, and a text parameter with choices is checked by the compiler as the
// schema checks it. tests/schema_validation.py validates files against the schemas.
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <set>
#include <sstream>

#include "engine/block.h"
#include "engine/block_registry.h"
#include "tests/test_util.h"

namespace wiresim {
namespace {

std::string ReadSource(const std::string& relative) {
  std::ifstream in(testing::SourceDir() + "/" + relative);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SchemaTest, CommittedSchemasAreTheCommandsOutput) {
  for (const auto& [args, file] :
       {std::pair<std::string, std::string>{"schema", "docs/schema/diagram.schema.json"},
        {"schema --sweep", "docs/schema/sweep.schema.json"}}) {
    auto r = testing::RunCli(args);
    ASSERT_EQ(r.exit_status, 0) << r.err;
    EXPECT_NE(r.out.find("\"$schema\": \"https://json-schema.org/draft/2020-12/schema\""),
              std::string::npos);
    EXPECT_EQ(ReadSource(file), r.out)
        << file << " is stale (a block type or parameter changed): regenerate it with "
        << "`build/wiresim " << args << " > " << file << "`";
  }
}

TEST(SchemaTest, EveryRegisteredTypeHasAClosedEntry) {
  auto r = testing::RunCli("schema");
  ASSERT_EQ(r.exit_status, 0) << r.err;
  for (const char* type : {"Gain", "PID", "TWBMR", "Scope", "Subsystem", "Inport"})
    EXPECT_NE(r.out.find(std::string("\"const\": \"") + type + "\""), std::string::npos) << type;
  auto blocks = testing::RunCli("blocks");
  size_t closed = 0;
  for (size_t at = r.out.find("\"additionalProperties\": false"); at != std::string::npos;
       at = r.out.find("\"additionalProperties\": false", at + 1))
    ++closed;
  // One per block type, plus the top level, the simulation mapping.
  size_t types = 0;
  std::istringstream lines(blocks.out);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("  ", 0) == 0) ++types;
  EXPECT_EQ(closed, types + 2) << "every block entry rejects unknown parameters";
}

// The keys the engine lists when it rejects an unknown simulation key.
std::set<std::string> EngineSimulationKeys() {
  std::string error = testing::CompileError(
      "wiresim: 1\nsimulation: {no_such_key: 1}\nblocks: {c: {type: Constant, value: 1}, t: "
      "{type: Terminator}}\nconnections: [c -> t]\n");
  std::set<std::string> keys;
  size_t open = error.find("(known: ");
  if (open == std::string::npos) return keys;
  std::string list = error.substr(open + 8, error.find(')', open) - open - 8);
  std::istringstream items(list);
  for (std::string key; std::getline(items, key, ',');)
    keys.insert(key.substr(key.find_first_not_of(' ')));
  return keys;
}

TEST(SchemaTest, SimulationKeysAreTheEnginesOwn) {
  std::set<std::string> engine = EngineSimulationKeys();
  ASSERT_GE(engine.size(), 10u);
  auto r = testing::RunCli("schema");
  ASSERT_EQ(r.exit_status, 0);
  std::string simulation = r.out.substr(r.out.find("\"simulation\": {\n      \"type\""));
  simulation = simulation.substr(0, simulation.find("\"additionalProperties\""));
  for (const std::string& key : engine)
    EXPECT_NE(simulation.find("\"" + key + "\": {"), std::string::npos)
        << "simulation key '" << key
        << "' is missing from tools/cli/schema_command.cc, SimulationSchema()";
}

// A block with a text parameter that takes one of a list, registered for this test only.
class ModeSink : public Block {
 public:
  explicit ModeSink(const BlockParams& /*params*/) { DeclareInput("in"); }
  void PropagateWidths(WidthContext& /*ctx*/) override {}
  void CalcOutputs(Context& /*ctx*/) const override {}
};

BlockTypeInfo ModeSinkInfo() {
  return {.name = "SchemaTestModeSink",
          .family = "Test",
          .description = "A sink with a mode, for the schema test.",
          .params = {{.name = "mode",
                      .kind = ParamKind::kText,
                      .default_value = "\"fast\"",
                      .description = "how",
                      .choices = {"fast", "slow"}}},
          .inputs = {{.name = "in",
                      .width = "inherited",
                      .feedthrough = "yes",
                      .description = "ignored"}},
          .factory = [](const BlockParams& p) { return std::make_unique<ModeSink>(p); }};
}
WIRESIM_REGISTER_BLOCK(ModeSinkInfo);

TEST(SchemaTest, TextChoicesAreCheckedByTheCompiler) {
  const std::string diagram =
      "wiresim: 1\nblocks:\n  c: {type: Constant, value: 1}\n  s: {type: SchemaTestModeSink, "
      "mode: MODE}\nconnections: [c -> s]\n";
  auto with = [&](const std::string& mode) {
    std::string text = diagram;
    return testing::CompileError(text.replace(text.find("MODE"), 4, mode));
  };
  EXPECT_EQ(with("slow"), "");
  EXPECT_EQ(with("fast"), "");
  EXPECT_EQ(with("medium"),
            "test.yaml:4:39: error: block 's': parameter 'mode': 'medium' is not one of 'fast', "
            "'slow'");
}

}  // namespace
}  // namespace wiresim
