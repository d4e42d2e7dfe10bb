// DIR/run.yaml (diagram-format.md, "Events and the record of a run"): it parses as YAML, its
// hashes are those sha256sum computes, and a run made from what it records alone reproduces
// the CSV byte for byte.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/compiler.h"
#include "engine/simulator.h"
#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::ReadAll;

using testing::RunCli;

// sha256sum's digest of `path`, an independent implementation.
std::string Sha256sum(const std::string& path) {
  std::string out;
  FILE* p = popen(("sha256sum '" + path + "'").c_str(), "r");
  char buf[256];
  while (p != nullptr && fgets(buf, sizeof buf, p) != nullptr) out += buf;
  if (p != nullptr) pclose(p);
  return out.substr(0, out.find(' '));
}

const char* kPlant = R"(wiresim: 1
parameters: {a: 1}
blocks:
  u: {type: Inport}
  x: {type: TransferFcn, num: [a], den: [1, a]}
  y: {type: Outport}
connections:
  - u -> x
  - x -> y
)";
const char* kTop = R"(wiresim: 1
parameters:
  amp: 2
  pole: 3
  den: [1, pole]
simulation: {stop_time: 5, rel_tol: 1e-7}
blocks:
  src: {type: Sine, amplitude: amp, frequency: 2}
  plant: {type: Subsystem, file: plant.yaml, parameters: {a: pole}}
  scope: {type: Scope, inputs: [u, y]}
connections:
  - src -> plant, scope.u
  - plant -> scope.y
)";

TEST(RunRecord, ParsesHashesEveryFileReadAndReproducesTheCsvByteForByte) {
  std::string dir = testing::TempDir();
  std::ofstream(dir + "/plant.yaml") << kPlant;
  std::ofstream(dir + "/top.yaml") << kTop;
  auto r = RunCli(
      "run top.yaml -o out --set amp=1.5 --set pole=4 --stop-time 3 --rel-tol 1e-8 --quiet", dir);
  ASSERT_EQ(r.exit_status, 0) << r.err;
  YAML::Node rec = YAML::LoadFile(dir + "/out/run.yaml");

  EXPECT_FALSE(rec["wiresim"].as<std::string>().empty());
  EXPECT_EQ(rec["diagram"].as<std::string>(), "top.yaml");
  ASSERT_EQ(rec["files"].size(), 2u);
  for (const auto& f : rec["files"])
    EXPECT_EQ(f["sha256"].as<std::string>(), Sha256sum(dir + "/" + f["path"].as<std::string>()))
        << f["path"].as<std::string>();
  ASSERT_EQ(rec["set"].size(), 2u);
  EXPECT_EQ(rec["set"][0].as<std::string>(), "amp=1.5");
  EXPECT_EQ(rec["parameters"]["amp"].as<double>(), 1.5);
  EXPECT_EQ(rec["parameters"]["den"][1].as<double>(), 4);  // evaluated after the override
  EXPECT_EQ(rec["simulation"]["stop_time"].as<double>(), 3);
  EXPECT_EQ(rec["simulation"]["rel_tol"].as<double>(), 1e-8);
  EXPECT_EQ(rec["simulation"]["solver"].as<std::string>(), "bdf");
  EXPECT_GT(rec["statistics"]["steps"].as<long>(), 0);
  EXPECT_GT(rec["statistics"]["rhs_evaluations"].as<long>(), 0);
  EXPECT_EQ(rec["exit_status"].as<int>(), 0);

  // Again, from the record alone: its overrides and every setting it says was in force.
  CompileOptions options;
  for (const auto& s : rec["set"]) options.sets.push_back(s.as<std::string>());
  auto cd = CompileDiagramFile(dir + "/" + rec["diagram"].as<std::string>(), options);
  SimulationSettings& s = cd->mutable_settings();
  const YAML::Node sim = rec["simulation"];
  s.start_time = sim["start_time"].as<double>();
  s.stop_time = sim["stop_time"].as<double>();
  ASSERT_TRUE(ParseSolverName(sim["solver"].as<std::string>(), &s.solver));
  s.rel_tol = sim["rel_tol"].as<double>();
  s.abs_tol = sim["abs_tol"].as<double>();
  std::string why;
  ASSERT_TRUE(ParseMaxStep(sim["max_step"].as<std::string>(), &s, &why)) << why;
  s.step = sim["step"].as<double>();
  s.output_interval = sim["output_interval"].as<double>();
  RunOptions run;
  run.output_dir = dir + "/again";
  Simulator(*cd, run).Run();
  const std::string first = ReadAll(dir + "/out/scope.csv");
  EXPECT_FALSE(first.empty());
  EXPECT_TRUE(first == ReadAll(dir + "/again/scope.csv")) << "the CSVs differ";
}

TEST(RunRecord, AFailedRunRecordsItsExitStatus) {
  std::string dir = testing::TempDir();
  std::ofstream(dir + "/d.yaml") << R"(wiresim: 1
blocks:
  one: {type: Constant, value: 1}
  s: {type: Sum, signs: "++"}
  scope: {type: Scope, inputs: [y]}
connections:
  - one -> s.in1
  - s -> s.in2, scope.y
)";
  auto r = RunCli("run d.yaml -o out --quiet", dir);
  ASSERT_EQ(r.exit_status, 1) << r.err;
  YAML::Node rec = YAML::LoadFile(dir + "/out/run.yaml");
  EXPECT_EQ(rec["exit_status"].as<int>(), 1);
  EXPECT_NE(rec["failure"].as<std::string>().find("algebraic loop"), std::string::npos);
}

// diagram-format.md: run.yaml holds a SHA-256 of every file the run read, and a FromFile's CSV
// is one: a CSV and its run.yaml must say exactly how it was made, data included.
TEST(RunRecord, HashesTheCsvAFromFileBlockRead) {
  std::string dir = testing::TempDir();
  std::filesystem::create_directories(dir + "/data");
  std::ofstream(dir + "/data/u.csv") << "time,u\n0,0\n1,2\n2,4\n";
  std::ofstream(dir + "/d.yaml") << R"(wiresim: 1
simulation: {stop_time: 2}
blocks:
  u: {type: FromFile, file: data/u.csv}
  scope: {type: Scope, inputs: [u]}
connections:
  - u -> scope.u
)";
  auto r = RunCli("run d.yaml -o out --quiet", dir);
  ASSERT_EQ(r.exit_status, 0) << r.err;
  YAML::Node rec = YAML::LoadFile(dir + "/out/run.yaml");
  ASSERT_EQ(rec["files"].size(), 2u) << ReadAll(dir + "/out/run.yaml");
  EXPECT_EQ(rec["files"][0]["path"].as<std::string>(), "d.yaml");
  EXPECT_EQ(rec["files"][1]["path"].as<std::string>(), "data/u.csv");
  EXPECT_EQ(rec["files"][1]["sha256"].as<std::string>(), Sha256sum(dir + "/data/u.csv"));
}

}  // namespace
}  // namespace wiresim
