// --resume never leaves a summary on disk with fewer rows than it started from: the rows an
// interrupted sweep wrote stay in DIR/summary.csv until a rewritten summary holding all of them
// (and the runs that fill its gaps) replaces it in one rename. A resumed sweep killed outright
// before its gaps are filled (SIGKILL, a crash, the machine going down) used to lose every loaded
// row after the first gap: Begin truncated the file and held those rows in memory.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "engine/sweep_output.h"
#include "engine/sweep_runner.h"
#include "test_util.h"
#include "tests/sweep_rows.h"

namespace wiresim {
namespace {

using testing::DoneRun;

struct ResumeFixture {
  std::string dir = testing::TempDir();
  std::string out = dir + "/out";
  SweepFile sweep;
  std::string rows[6];

  ResumeFixture() {
    std::ofstream(dir + "/d.yaml") << "wiresim: 1\nblocks: {}\n";
    std::ofstream(dir + "/s.yaml") << "wiresim_sweep: 1\n";
    sweep = ParseSweepText(
        "wiresim_sweep: 1\ndiagram: d.yaml\nrandom: {runs: 6}\nmetrics: {x: final(s.x)}\n",
        dir + "/s.yaml");
    for (long i = 0; i < 6; ++i) rows[i] = SummaryRow(sweep, DoneRun(i, 0.5 * i));
  }
  // An interrupted sweep's summary: runs 0, 1, 3 and 4 done, 2 and 5 not.
  std::string Interrupted() {
    SweepOutput first(sweep, out, [](long) { return true; });
    first.Begin();
    WriteInputDigests(out, sweep.path, {});
    for (long i : {0, 1, 3, 4}) first.Add(DoneRun(i, 0.5 * i));
    first.Finish();
    return testing::ReadAll(out + "/summary.csv");
  }
};

TEST(SweepResumeOutput, TheRowsOnDiskSurviveUntilTheGapsAreFilled) {
  ResumeFixture f;
  const std::string interrupted = f.Interrupted();
  ASSERT_EQ(interrupted, SummaryHeader(f.sweep) + f.rows[0] + f.rows[1] + f.rows[3] + f.rows[4]);

  SweepOutput resumed(f.sweep, f.out, [](long) { return true; });
  resumed.LoadExisting();
  resumed.Begin();
  // Killed here, the directory must still hold every row it had.
  EXPECT_EQ(testing::ReadAll(f.out + "/summary.csv"), interrupted);
  resumed.Add(DoneRun(2, 1.0));
  // Run 2 fills the gap: the summary now holds runs 0 to 4 in order, on disk.
  EXPECT_EQ(testing::ReadAll(f.out + "/summary.csv"),
            SummaryHeader(f.sweep) + f.rows[0] + f.rows[1] + f.rows[2] + f.rows[3] + f.rows[4]);
  resumed.Add(DoneRun(5, 2.5));
  resumed.Finish();
  std::string all = SummaryHeader(f.sweep);
  for (const std::string& row : f.rows) all += row;
  EXPECT_EQ(testing::ReadAll(f.out + "/summary.csv"), all);
  EXPECT_EQ(testing::ReadAll(f.out + "/messages.csv"), "run,status,message\n");
  EXPECT_FALSE(std::filesystem::exists(f.out + "/summary.csv.new"));
}

TEST(SweepResumeOutput, AResumeInterruptedAgainBeforeTheGapKeepsEveryRow) {
  ResumeFixture f;
  f.Interrupted();
  SweepOutput resumed(f.sweep, f.out, [](long) { return true; });
  resumed.LoadExisting();
  resumed.Begin();
  resumed.Add(DoneRun(5, 2.5));  // a run after the gap: run 2 is still missing
  resumed.Finish();              // interrupted: what is done is written, out of order
  SweepOutput again(f.sweep, f.out, [](long) { return true; });
  again.LoadExisting();
  EXPECT_EQ(again.done_count(), 5);
  EXPECT_FALSE(again.Done(2));
  again.Begin();
  again.Add(DoneRun(2, 1.0));
  again.Finish();
  std::string all = SummaryHeader(f.sweep);
  for (const std::string& row : f.rows) all += row;
  EXPECT_EQ(testing::ReadAll(f.out + "/summary.csv"), all);
}

TEST(SweepOutputFlush, ARowWrittenJustAfterAFlushReachesTheFileOnTheNextWakeUp) {
  // Quick runs, then a slow one: the last quick row must not wait in the buffer for the slow
  // run's row (a kill meanwhile would lose it, and a watcher would not see it).
  ResumeFixture f;
  SweepOutput output(f.sweep, f.out, [](long) { return true; });
  output.Begin();
  WriteInputDigests(f.out, f.sweep.path, {});
  output.Add(DoneRun(0, 0.0));
  output.Add(DoneRun(1, 0.5));
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  output.FlushIfDue();  // what the sweep's calling thread does when it wakes up
  EXPECT_EQ(testing::ReadAll(f.out + "/summary.csv"),
            SummaryHeader(f.sweep) + f.rows[0] + f.rows[1]);
  output.Finish();
}

}  // namespace
}  // namespace wiresim
