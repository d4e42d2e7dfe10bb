// Output-grid times a person can compare (issue 12): the row at 0.6 is at the double 0.6, is
// written `0.6`, and the diagram is evaluated at exactly that instant.
#include <gtest/gtest.h>

#include <charconv>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "engine/grid_time.h"
#include "engine/value.h"
#include "tests/test_util.h"

namespace wiresim {
namespace {

// The decimal `digits` (no sign, may hold a point) times the whole number i, by schoolbook
// multiplication on the digit string: an independent route to start + i * interval.
std::string TimesDecimal(const std::string& decimal, long i) {
  std::string digits;
  int decimals = 0;
  bool point = false;
  for (char c : decimal) {
    if (c == '.') {
      point = true;
      continue;
    }
    digits += c;
    if (point) ++decimals;
  }
  std::vector<int> product(digits.size() + 20, 0);
  long carry = 0;
  size_t k = 0;
  for (size_t j = digits.size(); j-- > 0; ++k) {
    long v = (digits[j] - '0') * i + carry;
    product[k] = static_cast<int>(v % 10);
    carry = v / 10;
  }
  while (carry > 0) {
    product[k++] = static_cast<int>(carry % 10);
    carry /= 10;
  }
  std::string text;
  for (size_t j = k; j-- > 0;) text += static_cast<char>('0' + product[j]);
  return text + "e-" + std::to_string(decimals);
}

std::string Shortest(double x) {
  char buf[40];
  auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

TEST(GridTimeTest, DecimalGridPointsAreTheNearestDoubles) {
  EXPECT_NE(6 * 0.1, 0.6);  // the trap
  DecimalGrid grid(0, 0.1);
  EXPECT_EQ(grid.Time(6), 0.6);
  EXPECT_EQ(grid.Time(3), 0.3);
  EXPECT_EQ(DecimalGrid(0.1, 0.1).Time(2), 0.3);  // not 0.1 + 0.2
  EXPECT_EQ(DecimalGrid(-1, 0.1).Time(3), -0.7);
  EXPECT_EQ(DecimalGrid(1e300, 1e-300).Time(1), 1e300 + 1e-300);  // no decimal fit: binary
  for (const char* interval : {"0.1", "0.01", "0.3333333333333333", "0.07", "2.5e-05"}) {
    SCOPED_TRACE(interval);
    DecimalGrid g(0, std::strtod(interval, nullptr));
    std::string fixed = interval;
    if (fixed == "2.5e-05") fixed = "0.000025";
    for (long i = 0; i <= 10000; ++i) {
      const double expected = std::strtod(TimesDecimal(fixed, i).c_str(), nullptr);
      ASSERT_EQ(g.Time(i), expected) << "i = " << i;
    }
  }
}

// A Clock recorded on a grid of 10001 rows: each row's time text is the shortest decimal of the
// grid point, and the clock (the time the diagram was evaluated at) equals it exactly.
void CheckGridRows(const std::string& interval_text, long rows) {
  SCOPED_TRACE(interval_text);
  const double stop = std::strtod(TimesDecimal(interval_text, rows - 1).c_str(), nullptr);
  std::string dir = testing::TempDir();
  std::ofstream(dir + "/g.yaml") << "wiresim: 1\nsimulation: {stop_time: " << Shortest(stop)
                                 << ", output_interval: " << interval_text
                                 << "}\nblocks:\n  c: {type: Clock}\n"
                                    "  scope: {type: Scope, inputs: [t]}\nconnections:\n"
                                    "  - c -> scope.t\n";
  testing::CliResult r = testing::RunCli("run g.yaml -o out -q", dir);
  ASSERT_EQ(r.exit_status, 0) << r.err;
  std::ifstream in(dir + "/out/scope.csv");
  std::string line;
  std::getline(in, line);
  long i = 0;
  while (std::getline(in, line)) {
    const std::string time_text = line.substr(0, line.find(','));
    const std::string expected =
        Shortest(std::strtod(TimesDecimal(interval_text, i).c_str(), nullptr));
    ASSERT_EQ(time_text, expected) << "row " << i;
    ASSERT_EQ(line.substr(line.find(',') + 1), expected) << "row " << i;  // evaluated there
    ++i;
  }
  EXPECT_EQ(i, rows);
}

TEST(GridTimeTest, CsvRowsCarryTheShortestDecimalOfTheGridPoint) {
  CheckGridRows("0.1", 10001);
  CheckGridRows("0.01", 10001);
  CheckGridRows("0.3333333333333333", 10001);
}

}  // namespace
}  // namespace wiresim
