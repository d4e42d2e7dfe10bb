// Loading and compiling one diagram file, nothing else: what `wiresim check` and `wiresim run`
// spend before they print or simulate.
//
//   build/compile_bench FILE [--repeat N]
//
// Each repetition: FlattenDiagram (read, parse, check the file, evaluate the parameters,
// instantiate the blocks, resolve the connections), then CompileFlat (widths, layout, order,
// loops), then the compiled diagram freed; this thread's CPU time of each, the median over the
// repetitions printed. The last line is the whole process's user and system time and its peak
// resident memory (getrusage), which is what bench/compile_bench.py compares between two builds,
// run alternately (A B A B) with one repetition each.
#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "engine/compiler.h"

namespace {

double ThreadSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double Seconds(const timeval& tv) {
  return static_cast<double>(tv.tv_sec) + 1e-6 * static_cast<double>(tv.tv_usec);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') {
    std::fprintf(stderr, "usage: %s FILE [--repeat N]\n", argv[0]);
    return 2;
  }
  const std::string path = argv[1];
  int repeat = 1;
  for (int i = 2; i < argc; ++i) {
    if (std::strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else {
      std::fprintf(stderr, "usage: %s FILE [--repeat N]\n", argv[0]);
      return 2;
    }
  }
  std::vector<double> load, compile, release;
  size_t blocks = 0;
  for (int r = 0; r < repeat; ++r) {
    try {
      const double t0 = ThreadSeconds();
      wiresim::FlatDiagram flat = wiresim::FlattenDiagram(path, {});
      const double t1 = ThreadSeconds();
      auto cd = wiresim::CompileFlat(std::move(flat));
      const double t2 = ThreadSeconds();
      blocks = cd->flat.blocks.size();
      cd.reset();
      const double t3 = ThreadSeconds();
      load.push_back(t1 - t0);
      compile.push_back(t2 - t1);
      release.push_back(t3 - t2);
    } catch (const wiresim::DiagramError& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 1;
    }
  }
  const double l = Median(load), c = Median(compile), f = Median(release);
  std::printf(
      "%zu blocks: load %.4f s, compile %.4f s, load + compile %.4f s (%.2f us/block), "
      "free %.4f s; median of %d\n",
      blocks, l, c, l + c, 1e6 * (l + c) / static_cast<double>(std::max<size_t>(blocks, 1)), f,
      repeat);
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  std::printf("process: user %.3f s, system %.3f s, max RSS %ld kB\n", Seconds(ru.ru_utime),
              Seconds(ru.ru_stime), ru.ru_maxrss);
  return 0;
}
