// The record of a run, DIR/run.yaml: with it, a CSV says exactly how it was made.
//
//   wiresim: version        diagram: path, and files: a SHA-256 of every diagram file read
//   set: the --set overrides, as given
//   parameters: the top-level workspace as evaluated (overrides applied)
//   simulation: every setting in force (command-line options applied)
//   statistics: steps, RHS evaluations, events, ... up to the end, the failure or the signal
//   status: completed, failed or interrupted; exit_status: 0, 1, or 128 + the signal
#pragma once

#include <string>
#include <vector>

#include "engine/compiled_diagram.h"
#include "engine/simulator.h"

namespace wiresim {

struct RunRecord {
  const CompiledDiagram* diagram = nullptr;
  std::vector<std::string> sets;
  SimulationStats stats;
  int exit_status = 0;
  std::string failure;  // the error of a failed or interrupted run, empty on success
};

// The run record as YAML text.
std::string RunRecordYaml(const RunRecord& record);
// Writes DIR/run.yaml (a temporary file renamed, so a reader never sees half of one). Returns
// "" or, when it cannot be written, why.
std::string WriteRunRecord(const std::string& dir, const RunRecord& record);

// wiresim's version, from CMake's project(VERSION).
const char* WiresimVersion();
// run.yaml's status: completed (0), failed (1) or interrupted (128 + the signal's number).
const char* RunStatusWord(int exit_status);

}  // namespace wiresim
