#include "engine/run_record.h"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "engine/run_record_text.h"
#include "engine/sha256.h"
#include "engine/value.h"

#ifndef WIRESIM_VERSION
#define WIRESIM_VERSION "unknown"
#endif

namespace wiresim {

namespace {

// Numbers as the CSVs write them: the shortest text that reads back as the same double.
std::string Number(double x) { return FormatDouble(x); }

void EmitValue(YAML::Emitter& out, const Value& v) {
  if (v.is_scalar()) {
    out << Number(v.scalar());
    return;
  }
  out << YAML::Flow << YAML::BeginSeq;
  const Eigen::MatrixXd& m = v.matrix();
  if (v.is_vector()) {
    for (int i = 0; i < v.size(); ++i) out << Number(v.vector()(i));
  } else {
    for (int r = 0; r < m.rows(); ++r) {
      out << YAML::Flow << YAML::BeginSeq;
      for (int c = 0; c < m.cols(); ++c) out << Number(m(r, c));
      out << YAML::EndSeq;
    }
  }
  out << YAML::EndSeq;
}

void EmitSettings(YAML::Emitter& out, const SimulationSettings& s) {
  out << YAML::Key << "simulation" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "start_time" << YAML::Value << Number(s.start_time);
  out << YAML::Key << "stop_time" << YAML::Value << Number(s.stop_time);
  out << YAML::Key << "solver" << YAML::Value << SolverName(s.solver);
  out << YAML::Key << "rel_tol" << YAML::Value << Number(s.rel_tol);
  out << YAML::Key << "abs_tol" << YAML::Value << Number(s.abs_tol);
  out << YAML::Key << "max_step" << YAML::Value << MaxStepText(s);
  out << YAML::Key << "max_step_in_force" << YAML::Value << Number(s.MaxStepLimit());
  out << YAML::Key << "step" << YAML::Value << Number(s.step);
  out << YAML::Key << "output_interval" << YAML::Value << Number(s.output_interval);
  out << YAML::Key << "algebraic_loops" << YAML::Value
      << (s.algebraic_loops == LoopPolicy::kSolve ? "solve" : "error");
  out << YAML::Key << "max_consecutive_zero_crossings" << YAML::Value
      << s.max_consecutive_zero_crossings;
  out << YAML::EndMap;
}

void EmitStatistics(YAML::Emitter& out, const SimulationStats& st) {
  out << YAML::Key << "statistics" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "steps" << YAML::Value << st.steps;
  out << YAML::Key << "rhs_evaluations" << YAML::Value << st.rhs_evaluations;
  out << YAML::Key << "events" << YAML::Value << st.events;
  out << YAML::Key << "zero_crossings" << YAML::Value << st.zero_crossings;
  out << YAML::Key << "start_time" << YAML::Value << Number(st.start_time);
  out << YAML::Key << "final_time" << YAML::Value << Number(st.final_time);
  out << YAML::Key << "stopped_by_block" << YAML::Value << st.stopped_by_block;
  if (st.stopped_by_block) out << YAML::Key << "stop_message" << YAML::Value << st.stop_message;
  out << YAML::EndMap;
}

}  // namespace

const char* WiresimVersion() { return WIRESIM_VERSION; }

const char* RunStatusWord(int exit_status) {
  return exit_status == 0 ? "completed" : exit_status > 128 ? "interrupted" : "failed";
}

namespace internal {

std::string EmitRunRecord(const RunRecord& r, const FileDigests& files) {
  const FlatDiagram& flat = r.diagram->flat;
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "wiresim" << YAML::Value << WiresimVersion();
  out << YAML::Key << "diagram" << YAML::Value << flat.path;
  out << YAML::Key << "files" << YAML::Value << YAML::BeginSeq;
  for (const auto& [path, digest] : files)
    out << YAML::BeginMap << YAML::Key << "path" << YAML::Value << path << YAML::Key << "sha256"
        << YAML::Value << digest << YAML::EndMap;
  out << YAML::EndSeq;
  out << YAML::Key << "set" << YAML::Value << YAML::BeginSeq;
  for (const std::string& s : r.sets) out << YAML::DoubleQuoted << s;
  out << YAML::EndSeq;
  out << YAML::Key << "parameters" << YAML::Value << YAML::BeginMap;
  for (const auto& [name, value] : flat.parameters) {
    out << YAML::Key << name << YAML::Value;
    EmitValue(out, value);
  }
  out << YAML::EndMap;
  EmitSettings(out, r.diagram->settings());
  EmitStatistics(out, r.stats);
  // completed (0), failed (1) or interrupted (128 + the signal's number).
  out << YAML::Key << "status" << YAML::Value << RunStatusWord(r.exit_status);
  out << YAML::Key << "exit_status" << YAML::Value << r.exit_status;
  if (!r.failure.empty()) out << YAML::Key << "failure" << YAML::Value << r.failure;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace internal

std::string RunRecordYaml(const RunRecord& r) {
  internal::FileDigests files;
  for (const std::string& f : r.diagram->flat.files_read) files.emplace_back(f, Sha256OfFile(f));
  std::string text;
  if (internal::WritePlainRunRecord(r, files, &text)) return text;
  return internal::EmitRunRecord(r, files);
}

std::string WriteRunRecord(const std::string& dir, const RunRecord& record) {
  const std::filesystem::path final_path = std::filesystem::path(dir) / "run.yaml";
  const std::filesystem::path temp_path = std::filesystem::path(dir) / "run.yaml.tmp";
  try {
    const std::string text = RunRecordYaml(record);
    {
      std::ofstream out(temp_path, std::ios::binary | std::ios::trunc);
      out << text;
      if (!out.flush()) return "cannot write '" + temp_path.string() + "'";
    }
    std::error_code ec;
    std::filesystem::rename(temp_path, final_path, ec);
    if (ec) return "cannot write '" + final_path.string() + "': " + ec.message();
  } catch (const std::exception& e) {
    return "cannot write '" + final_path.string() + "': " + e.what();
  }
  return "";
}

}  // namespace wiresim
