// `wiresim linearize` and `wiresim lqr` from the command line: the TWBMR plant's poles and
// transfer functions of twbmr-model.md, and exact recovery of a known linear system.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::RunCli;

// Relative agreement to 4 significant digits: |a - b| <= 5e-5 |b| (plus a floor for zeros).
void ExpectSig4(double actual, double expected, const std::string& what) {
  EXPECT_NEAR(actual, expected, 5e-5 * std::abs(expected) + 1e-9) << what;
}

std::vector<double> Vec(const YAML::Node& n) { return n.as<std::vector<double>>(); }

TEST(LinearizeCli, TwbmrPolesAndTransferFunctionsOfTheModelPage) {
  auto r =
      RunCli("linearize '" + testing::SourceDir() + "/tests/diagrams/twbmr_linearize.yaml' --tf");
  ASSERT_EQ(r.exit_status, 0) << r.err;
  YAML::Node y = YAML::Load(r.out);
  // Open-loop poles: 0, -0.00783, -13.11356, +13.11166 rad/s.
  std::vector<double> poles = Vec(y["poles"]);
  std::sort(poles.begin(), poles.end());
  ASSERT_EQ(poles.size(), 4u);
  ExpectSig4(poles[0], -13.11356, "pole 1");
  ExpectSig4(poles[1], -0.00783, "pole 2");
  EXPECT_NEAR(poles[2], 0, 1e-9);
  ExpectSig4(poles[3], 13.11166, "pole 4");
  // A and B of equation (3), corrected.
  ExpectSig4(y["A"][1][1].as<double>(), -0.00973125, "A(2,2)");
  ExpectSig4(y["A"][1][2].as<double>(), 11.148054, "A(2,3)");
  ExpectSig4(y["A"][3][1].as<double>(), -0.02931862, "A(4,2)");
  ExpectSig4(y["A"][3][2].as<double>(), 171.94055, "A(4,3)");
  ExpectSig4(y["B"][1][0].as<double>(), 0.08153343, "B(2)");
  ExpectSig4(y["B"][3][0].as<double>(), 0.24564642, "B(4)");
  // x/Va = (0.08153343 s^2 - 11.280420) / (s^4 + 0.00973125 s^3 - 171.94055 s^2 - 1.3463517 s)
  ASSERT_EQ(y["tf"].size(), 2u);
  std::vector<double> num_x = Vec(y["tf"][0]["num"]), den = Vec(y["tf"][0]["den"]);
  ASSERT_EQ(num_x.size(), 3u);
  ExpectSig4(num_x[0], 0.08153343, "x num s^2");
  EXPECT_NEAR(num_x[1], 0, 1e-9);
  ExpectSig4(num_x[2], -11.280420, "x num s^0");
  ASSERT_EQ(den.size(), 5u);
  EXPECT_EQ(den[0], 1);
  ExpectSig4(den[1], 0.00973125, "den s^3");
  ExpectSig4(den[2], -171.94055, "den s^2");
  ExpectSig4(den[3], -1.3463517, "den s");
  EXPECT_NEAR(den[4], 0, 1e-9);
  // theta/Va = 0.24564642 s^2 / (same): the s^2 that equation (39) drops.
  std::vector<double> num_t = Vec(y["tf"][1]["num"]);
  ASSERT_EQ(num_t.size(), 3u);
  ExpectSig4(num_t[0], 0.24564642, "theta num s^2");
  EXPECT_NEAR(num_t[1], 0, 1e-9);
  EXPECT_NEAR(num_t[2], 0, 1e-9);
}

TEST(LinearizeCli, RecoversAKnownStateSpaceSystem) {
  std::string dir = testing::TempDir();
  std::ofstream(dir + "/ss.yaml") << R"(wiresim: 1
blocks:
  u: {type: Inport, width: 2}
  sys:
    type: StateSpace
    A: [[-1, 2], [-3, -4]]
    B: [[1, 0], [0, 2]]
    C: [[1, 1]]
    D: [[0, 0.5]]
  y: {type: Outport}
connections:
  - u -> sys
  - sys -> y
)";
  auto r = RunCli("linearize '" + dir + "/ss.yaml'");
  ASSERT_EQ(r.exit_status, 0) << r.err;
  YAML::Node y = YAML::Load(r.out);
  const double A[2][2] = {{-1, 2}, {-3, -4}}, B[2][2] = {{1, 0}, {0, 2}};
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(y["A"][i][j].as<double>(), A[i][j], 1e-8);  // central differences, exact
      EXPECT_NEAR(y["B"][i][j].as<double>(), B[i][j], 1e-8);  // for a linear system to rounding
    }
  EXPECT_NEAR(y["C"][0][0].as<double>(), 1, 1e-8);
  EXPECT_NEAR(y["D"][0][1].as<double>(), 0.5, 1e-8);
  EXPECT_EQ(y["inputs"][1].as<std::string>(), "u[2]");
  // Poles of A: -2.5 +- i sqrt(23)/2, printed as strings.
  EXPECT_NE(r.out.find("-2.5"), std::string::npos) << r.out;
}

TEST(LqrCli, PrintsGainsAndAStableLoop) {
  auto r = RunCli("lqr");
  ASSERT_EQ(r.exit_status, 0) << r.err;
  YAML::Node y = YAML::Load(r.out);
  for (const char* k : {"Kpx", "Kix", "Kdx", "Kp_theta", "Ki_theta", "Kd_theta"})
    EXPECT_TRUE(y["pid"][k].IsDefined()) << k;
  // The angle loop must beat gravity: Kp_theta above 171.94/0.2456 = 700 V/rad.
  EXPECT_GT(y["pid"]["Kp_theta"].as<double>(), 700);
  for (const auto& p : y["closed_loop_poles"]) EXPECT_LT(p["re"].as<double>(), 0);
  auto bad = RunCli("lqr --q 1 2 3");
  EXPECT_EQ(bad.exit_status, 2);
}

}  // namespace
}  // namespace wiresim
