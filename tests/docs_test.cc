// Reference documentation that cannot drift: docs/blocks.md is `wiresim blocks --markdown`.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "tests/test_util.h"

namespace wiresim {
namespace {

TEST(DocsTest, BlockReferenceIsTheRegistrysOwnOutput) {
  auto r = testing::RunCli("blocks --markdown");
  ASSERT_EQ(r.exit_status, 0) << r.err;
  std::ifstream in(testing::SourceDir() + "/docs/blocks.md");
  std::stringstream committed;
  committed << in.rdbuf();
  EXPECT_EQ(committed.str(), r.out)
      << "docs/blocks.md is stale: regenerate it with `build/wiresim blocks --markdown > "
         "docs/blocks.md`";
}

TEST(DocsTest, EveryCatalogueTypeOfTheSpecIsRegistered) {
  auto r = testing::RunCli("blocks");
  ASSERT_EQ(r.exit_status, 0) << r.err;
  for (const char* type :
       {"Constant",   "Step",      "Ramp",           "Sine",          "Clock",       "UniformNoise",
        "Gain",       "Sum",       "Product",        "Fcn",           "Abs",         "Sign",
        "Saturation", "Mux",       "Demux",          "Integrator",    "TransferFcn", "StateSpace",
        "PID",        "PadeDelay", "TransportDelay", "ZeroOrderHold", "UnitDelay",   "Scope",
        "Terminator", "Stop",      "Subsystem",      "Inport",        "Outport",     "TWBMR",
        "SlidingMode"})
    EXPECT_NE(r.out.find(std::string("  ") + type + " "), std::string::npos) << type;
  auto one = testing::RunCli("blocks PID");
  EXPECT_EQ(one.exit_status, 0);
  EXPECT_NE(one.out.find("anti-windup"), std::string::npos) << one.out;
  auto unknown = testing::RunCli("blocks Gian");
  EXPECT_EQ(unknown.exit_status, 2);
  EXPECT_NE(unknown.err.find("did you mean 'Gain'"), std::string::npos) << unknown.err;
}

}  // namespace
}  // namespace wiresim
