// wiresim and MPI launchers: the executable links no MPI (its MPI calls live in the module
// wiresim-mpi.so next to it, loaded only when a launcher started several ranks of a sweep); a
// wiresim without that module refuses several ranks; and an mpirun sweep ended by SIGTERM to
// its ranks (what a batch scheduler's cancel sends) leaves a summary that --resume completes to
// the bytes of an uninterrupted one.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <vector>

#include "test_util.h"

namespace wiresim {
namespace {

using testing::ReadAll;
using testing::TempDir;
using testing::Write;

int Shell(const std::string& script) {
  const int status = std::system(script.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// The libraries the dynamic loader would load for `binary`, as ldd prints them.
std::string LoadedLibraries(const std::string& binary) {
  const std::string dir = TempDir();
  EXPECT_EQ(Shell("LD_TRACE_LOADED_OBJECTS=1 '" + binary + "' > '" + dir + "/libs'"), 0);
  return ReadAll(dir + "/libs");
}

// The ELF file's type (ET_EXEC 2, ET_DYN 3: position-independent) and its program headers
// types (PT_INTERP 3: a dynamic loader; PT_GNU_EH_FRAME: the unwinder's index of its frames).
struct ElfHeaders {
  uint16_t type = 0;
  std::vector<uint32_t> segments;
  bool Has(uint32_t segment) const {
    return std::find(segments.begin(), segments.end(), segment) != segments.end();
  }
};
constexpr uint32_t kInterp = 3, kEhFrameHeader = 0x6474e550;

ElfHeaders ReadElfHeaders(const std::string& binary) {
  const std::string elf = ReadAll(binary);
  ElfHeaders h;
  EXPECT_GE(elf.size(), 64u);
  EXPECT_EQ(elf.substr(0, 4),
            "\x7f"
            "ELF");
  if (elf.size() < 64) return h;
  uint64_t phoff;
  uint16_t phentsize, phnum;
  std::memcpy(&h.type, elf.data() + 16, 2);
  std::memcpy(&phoff, elf.data() + 32, 8);
  std::memcpy(&phentsize, elf.data() + 54, 2);
  std::memcpy(&phnum, elf.data() + 56, 2);
  for (uint16_t i = 0; i < phnum && phoff + (i + 1u) * phentsize <= elf.size(); ++i) {
    uint32_t segment;
    std::memcpy(&segment, elf.data() + phoff + uint64_t{i} * phentsize, 4);
    h.segments.push_back(segment);
  }
  return h;
}

bool HasInterpreter(const std::string& binary) { return ReadElfHeaders(binary).Has(kInterp); }

TEST(MpiLaunch, TheStaticExecutableKeepsRandomizationAndItsUnwindIndex) {
#ifndef WIRESIM_MPI_BINARY
  GTEST_SKIP() << "wiresim is linked dynamically";
#endif
  // -static-pie, not -static: position-independent (ASLR), and with PT_GNU_EH_FRAME, without
  // which the first exception sorts every frame descriptor of the program (20x --version).
  const ElfHeaders h = ReadElfHeaders(WIRESIM_BINARY);
  EXPECT_EQ(h.type, 3);
  EXPECT_TRUE(h.Has(kEhFrameHeader));
  EXPECT_FALSE(h.Has(kInterp));
  // An error, thrown and caught, is still reported.
  const std::string dir = TempDir();
  const std::string check =
      std::string("'") + WIRESIM_BINARY + "' check '" + dir + "/none.yaml' 2> '" + dir + "/err'";
  EXPECT_EQ(Shell(check), 2);
  EXPECT_NE(ReadAll(dir + "/err").find("none.yaml"), std::string::npos) << ReadAll(dir + "/err");
}

TEST(MpiLaunch, TheExecutableLoadsNoMpiLibrary) {
#ifdef WIRESIM_MPI_BINARY
  // wiresim is static: no loader, no library at all; wiresim-mpi, which it runs under a
  // launcher, loads its MPI module only then.
  EXPECT_FALSE(HasInterpreter(WIRESIM_BINARY));
  EXPECT_TRUE(HasInterpreter(WIRESIM_MPI_BINARY));
  const std::string libs = LoadedLibraries(WIRESIM_MPI_BINARY);
#else
  const std::string libs = LoadedLibraries(WIRESIM_BINARY);
#endif
  EXPECT_NE(libs.find("libc.so"), std::string::npos) << libs;  // the list is real
  for (const char* mpi : {"libmpi", "libopen-rte", "libopen-pal", "libhwloc", "libcrypto"})
    EXPECT_EQ(libs.find(mpi), std::string::npos) << mpi << " in\n" << libs;
}

TEST(MpiLaunch, UnderALauncherTheStaticExecutableRunsTheMpiOneWithTheSameArguments) {
#ifndef WIRESIM_MPI_BINARY
  GTEST_SKIP() << "wiresim is linked dynamically and loads the MPI module itself";
#endif
  // A copy of wiresim beside a stand-in wiresim-mpi that records how it was started.
  const std::string dir = TempDir();
  std::filesystem::copy_file(WIRESIM_BINARY, dir + "/wiresim");
  Write(dir, "wiresim-mpi", "#!/bin/sh\necho \"$0 $*\" > \"$(dirname \"$0\")/ran\"\nexit 7\n");
  std::filesystem::permissions(dir + "/wiresim-mpi", std::filesystem::perms::owner_all);
  for (const char* launcher : {"OMPI_COMM_WORLD_SIZE=2", "PMI_SIZE=3", "PMIX_SIZE=2"}) {
    std::filesystem::remove(dir + "/ran");
    EXPECT_EQ(Shell("cd '" + dir + "' && " + launcher + " ./wiresim sweep 's 1.yaml' -q -o out"), 7)
        << launcher;
    EXPECT_EQ(ReadAll(dir + "/ran"),
              std::filesystem::canonical(dir).string() + "/wiresim-mpi sweep s 1.yaml -q -o out\n")
        << launcher;
  }
  // One rank, or no launcher: wiresim itself (it prints its version).
  std::filesystem::remove(dir + "/ran");
  EXPECT_EQ(Shell("cd '" + dir + "' && OMPI_COMM_WORLD_SIZE=1 ./wiresim --version > v"), 0);
  EXPECT_EQ(Shell("cd '" + dir + "' && ./wiresim --version >> v"), 0);
  EXPECT_FALSE(std::filesystem::exists(dir + "/ran"));
  const std::string v = ReadAll(dir + "/v");
  EXPECT_EQ(v.substr(0, 8), "wiresim ") << v;
  EXPECT_EQ(v.substr(0, v.size() / 2), v.substr(v.size() / 2)) << v;  // the same line twice
}

TEST(MpiLaunch, SeveralRanksWithoutTheModuleAreRefused) {
  // A copy of the executable alone in a directory: no wiresim-mpi.so beside it. The launcher's
  // variable is all it sees of mpirun.
  const std::string dir = TempDir();
  std::filesystem::copy_file(WIRESIM_BINARY, dir + "/wiresim");
  Write(dir, "lag.yaml", testing::LagDiagram(1));
  Write(dir, "s.yaml", "wiresim_sweep: 1\ndiagram: lag.yaml\ngrid: {tau: [1, 2]}\n");
  const int status = Shell("cd '" + dir +
                           "' && OMPI_COMM_WORLD_SIZE=2 ./wiresim sweep s.yaml -q -o out "
                           "2> err");
  EXPECT_EQ(status, 2);
  const std::string err = ReadAll(dir + "/err");
  EXPECT_NE(err.find("mpirun started several copies"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/summary.csv"));
  // One rank is no MPI job: it runs as without a launcher.
  EXPECT_EQ(Shell("cd '" + dir + "' && OMPI_COMM_WORLD_SIZE=1 ./wiresim sweep s.yaml -q -o one"),
            0);
  EXPECT_TRUE(std::filesystem::exists(dir + "/one/summary.csv"));
}

// About 1.5 ms a run at w = 10 and 40 ms at w = 3000 (a run checks for the signal as it goes).
constexpr const char* kOscillator = R"(wiresim: 1
parameters: {w: 10}
simulation: {stop_time: 10}
blocks:
  u: {type: Sine, amplitude: 1, frequency: w}
  g: {type: TransferFcn, num: [1], den: [1, 0.1, 100]}
  scope: {type: Scope, inputs: [y]}
connections:
  - u -> g
  - g -> scope.y
)";

TEST(MpiLaunch, RanksEndedBySigtermLeaveASummaryThatResumeCompletes) {
#ifndef WIRESIM_MPIEXEC
  GTEST_SKIP() << "MPI was not found at build time: wiresim has no mpirun support";
#else
  const std::string dir = TempDir();
  Write(dir, "osc.yaml", kOscillator);
  // 8 quick runs, then 6 slow ones (about 0.2 s each) that are still running when the signal
  // comes: rows reach the file at most every 50 ms, so the window must be wider than that.
  std::string grid = "[10, 10.5, 11, 11.5, 12, 12.5, 13, 13.5";
  for (int w = 20000; w < 20006; ++w) grid += ", " + std::to_string(w);
  Write(dir, "s.yaml",
        "wiresim_sweep: 1\ndiagram: osc.yaml\ngrid: {w: " + grid +
            "]}\nmetrics: {peak: max_abs(scope.y)}\n");
  const std::string wiresim = std::string("'") + WIRESIM_BINARY + "'";
  const std::string root = ::getuid() == 0 ? " --allow-run-as-root" : "";
  // SIGTERM to mpirun's children (the ranks) once rank 0 has written a few rows. mpirun then
  // waits odls_base_sigkill_timeout (1 s) twice before it ends; 0 here, for a fast test.
  const std::string script =
      "cd '" + dir + "' && ('" + WIRESIM_MPIEXEC +
      "' -n 2 --oversubscribe --mca odls_base_sigkill_timeout 0" + root + " " + wiresim +
      " sweep s.yaml -q -o cut > mpi.log 2>&1 & pid=$!; for i in $(seq 3000); do "
      "[ -f cut/summary.csv ] && [ $(wc -l < cut/summary.csv) -ge 4 ] && break; sleep 0.01; "
      "done; pkill -TERM -P $pid; wait $pid; echo $? > status)";
  ASSERT_EQ(Shell(script), 0);
  ASSERT_EQ(Shell("cd '" + dir + "' && " + wiresim + " sweep s.yaml -q -o full --jobs 2"), 0);
  const std::string full = ReadAll(dir + "/full/summary.csv");
  const std::string cut = ReadAll(dir + "/cut/summary.csv");
  if (std::stoi(ReadAll(dir + "/status")) == 0) GTEST_SKIP() << "finished before the signal";
  // Whole rows of the uninterrupted summary only, some missing.
  ASSERT_FALSE(cut.empty());
  EXPECT_EQ(cut.back(), '\n');
  std::istringstream rows(cut);
  int n = 0;
  for (std::string line; std::getline(rows, line); ++n)
    EXPECT_NE(full.find(line + "\n"), std::string::npos) << line;
  EXPECT_LT(n, 14) << ReadAll(dir + "/mpi.log");
  ASSERT_EQ(Shell("cd '" + dir + "' && " + wiresim + " sweep s.yaml -q -o cut --resume --jobs 2"),
            0);
  EXPECT_EQ(ReadAll(dir + "/cut/summary.csv"), full);
#endif
}

}  // namespace
}  // namespace wiresim
