// `wiresim plot DIR`: a picture of every Scope CSV of a run, through gnuplot: DIR/<scope>.png
// and DIR/<scope>.svg, one panel per signal stacked over a shared time axis, each panel labelled
// with its column's name. No script to write: the CSV header says everything needed.
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "tools/cli/commands.h"
#include "tools/cli/run_outputs.h"

namespace wiresim::cli {

namespace {

namespace fs = std::filesystem;

// A text inside a gnuplot single-quoted string ('' stands for ').
std::string Quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// A y range for a column that gnuplot would find empty (a constant signal), else autoscale.
std::string YRange(const std::vector<double>& v) {
  double lo = INFINITY, hi = -INFINITY;
  for (double x : v)
    if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  if (!(lo == hi)) return "set autoscale y\n";
  double pad = lo == 0 ? 1 : std::abs(lo) * 0.1;
  std::ostringstream r;
  r.precision(17);
  r << "set yrange [" << lo - pad << ":" << hi + pad << "]\n";
  return r.str();
}

// The gnuplot commands that draw one panel per signal of `table` on the terminal set before.
std::string Panels(const std::string& csv, const std::string& title, const ScopeTable& table) {
  std::ostringstream g;
  const size_t n = table.columns.size() - 1;
  g << "set multiplot layout " << n << ",1 title " << Quoted(title) << " noenhanced\n";
  for (size_t i = 1; i <= n; ++i) {
    g << "set ylabel " << Quoted(table.columns[i]) << " noenhanced\n"
      << YRange(table.values[i - 1]);
    if (i == n) g << "set xlabel 'time [s]'\n";
    g << "plot " << Quoted(csv) << " skip 1 using 1:" << i + 1 << " with lines lw 1.5 lc rgb '"
      << (i % 2 ? "#1f5fa8" : "#c0392b") << "'\n";
  }
  return g.str() + "unset multiplot\nunset xlabel\n";
}

std::string Script(const fs::path& csv, const ScopeTable& table) {
  const size_t n = table.columns.size() - 1;
  const int height = 110 + 170 * static_cast<int>(n);
  const fs::path stem = csv.parent_path() / csv.stem();
  std::ostringstream g;
  g << "set datafile separator ','\nset key noautotitle\nset grid\n"
       "set lmargin 12\nset tmargin 1.5\nset bmargin 3\n";
  const std::string panels = Panels(csv.string(), csv.stem().string(), table);
  g << "set terminal pngcairo size 1000," << height << " font 'sans,10'\n"
    << "set output " << Quoted(stem.string() + ".png") << "\n"
    << panels << "set output\n";
  g << "set terminal svg size 1000," << height << " dynamic font 'sans,10'\n"
    << "set output " << Quoted(stem.string() + ".svg") << "\n"
    << panels << "set output\n";
  return g.str();
}

// Runs gnuplot on `script`; returns its exit status (127: gnuplot is not installed).
int RunGnuplot(const std::string& script) {
  FILE* pipe = popen("gnuplot 2>&1", "w");
  if (pipe == nullptr) return 127;
  std::fwrite(script.data(), 1, script.size(), pipe);
  int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

}  // namespace

int Plot(const std::string& dir) {
  std::vector<fs::path> csvs = ScopeCsvs(dir);
  if (csvs.empty()) {
    std::cerr << "wiresim: error: no Scope CSV in '" << dir << "' (run a diagram first)\n";
    return 2;
  }
  int drawn = 0;
  for (const fs::path& csv : csvs) {
    ScopeTable table = ReadScopeCsv(csv.string());
    if (table.columns.size() < 2 || table.time.empty()) {
      std::cerr << "wiresim: " << csv.string() << ": no rows to draw, skipped\n";
      continue;
    }
    int status = RunGnuplot(Script(csv, table));
    if (status == 127) {
      std::cerr << "wiresim: error: gnuplot not found (Debian: apt-get install gnuplot-nox)\n";
      return 2;
    }
    if (status != 0) {
      std::cerr << "wiresim: error: gnuplot failed on " << csv.string() << "\n";
      return 1;
    }
    std::cout << (csv.parent_path() / csv.stem()).string() << ".png, .svg\n";
    ++drawn;
  }
  return drawn > 0 ? 0 : 2;
}

}  // namespace wiresim::cli
