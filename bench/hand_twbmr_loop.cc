// The TWBMR + two-PID loop of bench/twbmr_pid_loop.yaml as a whole program written by hand on
// CVODE, for comparing whole processes with `wiresim run bench/twbmr_pid_loop.yaml -o DIR`:
//   hand_twbmr_loop DIR   writes DIR/scope.csv (time, x, theta, Va) as wiresim's Scope does.
// Built twice: against the CVODE CMake found (hand_twbmr_loop) and against Debian's stock
// shared library (hand_twbmr_loop_stock), the program a user would build today.
#include <cstdio>
#include <string>

#include "bench/hand_loops.h"

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : ".";
  std::FILE* csv = std::fopen((dir + "/scope.csv").c_str(), "w");
  if (!csv) {
    std::perror((dir + "/scope.csv").c_str());
    return 1;
  }
  const wiresim::bench::HandRun r = wiresim::bench::RunTwbmrPidByHand(csv);
  if (std::fclose(csv) != 0) return 1;
  std::printf("%ld steps, %ld RHS evaluations\n", r.steps, r.rhs_evaluations);
  return 0;
}
