#include "tests/test_util.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/compiler.h"
#include "engine/simulator.h"

namespace wiresim::testing {

namespace {

// Temporary directories made by this process, removed when it exits.
struct TempDirs {
  std::vector<std::string> dirs;
  ~TempDirs() {
    std::error_code ec;
    for (const std::string& d : dirs) std::filesystem::remove_all(d, ec);
  }
};
TempDirs& Temps() {
  static TempDirs t;
  return t;
}

void WriteFile(const std::string& path, const std::string& text) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path) << text;
}

}  // namespace

std::string TempDir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "wiresim_test_XXXXXX").string();
  std::vector<char> buf(pattern.begin(), pattern.end());
  buf.push_back('\0');
  if (mkdtemp(buf.data()) == nullptr) ADD_FAILURE() << "mkdtemp failed";
  Temps().dirs.push_back(buf.data());
  return buf.data();
}

std::string SourceDir() { return WIRESIM_SOURCE_DIR; }

std::vector<double> ScopeData::Column(const std::string& name) const {
  for (size_t c = 0; c < columns.size(); ++c) {
    if (columns[c] != name) continue;
    std::vector<double> v;
    for (const auto& row : rows) v.push_back(row[c]);
    return v;
  }
  ADD_FAILURE() << "no column '" << name << "'";
  return {};
}

double ScopeData::At(const std::string& name, double t) const {
  std::vector<double> time = Column("time"), v = Column(name);
  size_t best = 0;
  for (size_t i = 0; i < time.size(); ++i)
    if (std::abs(time[i] - t) < std::abs(time[best] - t)) best = i;
  return v.empty() ? NAN : v[best];
}

const ScopeData& Scope(const RunResult& r, const std::string& name) {
  static const ScopeData kEmpty;
  auto it = r.scopes.find(name);
  if (it == r.scopes.end()) {
    ADD_FAILURE() << "no CSV for scope '" << name << "' (error: " << r.error << ")";
    return kEmpty;
  }
  return it->second;
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Write(const std::string& dir, const std::string& name, const std::string& text) {
  std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string LagDiagram(double stop_time) {
  std::ostringstream text;
  text << "wiresim: 1\nparameters: {k: 1, tau: 1}\nsimulation: {stop_time: " << stop_time
       << "}\nblocks:\n  u: {type: Step, time: 0, before: 0, after: 1}\n"
          "  g: {type: TransferFcn, num: [k], den: [tau, 1]}\n"
          "  scope: {type: Scope, inputs: [y]}\nconnections:\n  - u -> g\n  - g -> scope.y\n";
  return text.str();
}

std::string BlowUpDiagram(const std::string& simulation) {
  return "wiresim: 1\nsimulation: " + simulation +
         "\nblocks:\n  x: {type: Integrator, initial: 1}\n  sq: {type: Fcn, expr: u^2}\n"
         "  scope: {type: Scope, inputs: [x]}\nconnections:\n  - x -> sq, scope.x\n"
         "  - sq -> x\n";
}

ScopeData ReadCsv(const std::string& path) {
  ScopeData data;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return data;
  std::stringstream header(line);
  for (std::string cell; std::getline(header, cell, ',');) data.columns.push_back(cell);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');)
      row.push_back(std::strtod(cell.c_str(), nullptr));
    data.rows.push_back(std::move(row));
  }
  return data;
}

RunResult RunYaml(const std::string& yaml, const std::vector<std::string>& sets,
                  const std::map<std::string, std::string>& extra_files,
                  const std::string& file_name) {
  RunResult result;
  std::string dir = TempDir();
  for (const auto& [name, text] : extra_files) WriteFile(dir + "/" + name, text);
  std::string path = dir + "/" + file_name;
  WriteFile(path, yaml);
  std::string out = dir + "/out";
  try {
    CompileOptions options;
    options.sets = sets;
    auto cd = CompileDiagramFile(path, options);
    RunOptions run;
    run.output_dir = out;
    Simulator sim(*cd, run);
    try {
      SimulationStats stats = sim.Run();
      result.steps = stats.steps;
      result.rhs_evaluations = stats.rhs_evaluations;
      result.events = stats.events;
      result.final_time = stats.final_time;
    } catch (const SimulationError& e) {
      result.exit_status = 1;
      result.error = e.what();
      result.final_time = e.time_sec();
    }
  } catch (const DiagramError& e) {
    result.exit_status = 2;
    result.error = e.Formatted();
    return result;
  }
  std::error_code ec;
  if (std::filesystem::is_directory(out, ec)) {
    for (const auto& entry : std::filesystem::directory_iterator(out)) {
      if (entry.path().extension() != ".csv") continue;
      result.scopes[entry.path().stem().string()] = ReadCsv(entry.path().string());
    }
  }
  return result;
}

std::string CompileError(const std::string& yaml,
                         const std::map<std::string, std::string>& extra_files,
                         const std::string& file_name) {
  std::string dir = TempDir();
  for (const auto& [name, text] : extra_files) WriteFile(dir + "/" + name, text);
  std::string path = dir + "/" + file_name;
  WriteFile(path, yaml);
  try {
    CompileDiagramFile(path);
  } catch (const DiagramError& e) {
    // Report the location relative to the temporary directory: "test.yaml:3:5: error: ...".
    std::string msg = e.Formatted();
    size_t pos;
    while ((pos = msg.find(dir + "/")) != std::string::npos) msg.erase(pos, dir.size() + 1);
    return msg;
  }
  return "";
}

CliResult RunCli(const std::string& args, const std::string& working_dir) {
  CliResult result;
  std::string dir = TempDir();
  std::string out_file = dir + "/stdout", err_file = dir + "/stderr";
  std::string cmd = (working_dir.empty() ? "" : "cd '" + working_dir + "' && ") + std::string("'") +
                    WIRESIM_BINARY + "' " + args + " >'" + out_file + "' 2>'" + err_file +
                    "' </dev/null";
  int status = std::system(cmd.c_str());
  result.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::ifstream o(out_file), e(err_file);
  std::stringstream so, se;
  so << o.rdbuf();
  se << e.rdbuf();
  result.out = so.str();
  result.err = se.str();
  return result;
}

}  // namespace wiresim::testing
