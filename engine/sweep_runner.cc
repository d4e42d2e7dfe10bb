#include "engine/sweep_runner.h"

#include <algorithm>
#include <new>

#include "engine/compiler.h"
#include "engine/expression.h"
#include "engine/recorder.h"
#include "engine/simulator.h"
#include "engine/sweep_metrics.h"
#include "engine/sweep_names.h"
#include "engine/value.h"

namespace wiresim {

namespace {

// The run's plain names (no dot) with numeric values, for the metrics' arguments.
Workspace MetricWorkspace(const SweepFile& sweep, const RunPoint& point) {
  Workspace ws;
  auto define = [&ws](const std::string& name, const YNode& value, const SourceLoc& loc) {
    if (name.find('.') != std::string::npos || IsReservedName(name)) return;
    try {
      Value v = EvaluateValue(value, ws, "'" + name + "'");
      ws.Define(name, std::move(v), loc);
    } catch (const DiagramError&) {
      // Text or a boolean: not a number, so no metric argument can use it.
    }
  };
  for (const SweepSet& s : sweep.sets) define(s.name, *s.value, s.loc);
  for (size_t k = 0; k < sweep.grid.size(); ++k)
    define(sweep.grid[k].name, *point.grid_values[k], sweep.grid[k].loc);
  for (size_t k = 0; k < sweep.draws.size(); ++k)
    define(sweep.draws[k].name,
           YNode::Scalar(FormatDouble(point.drawn[k]), false, sweep.draws[k].loc),
           sweep.draws[k].loc);
  return ws;
}

std::vector<double> MetricArgs(const SweepMetric& m, const Workspace& ws) {
  std::vector<double> args;
  for (const YNode& a : m.args) {
    Value v = EvaluateValue(a, ws, "metric '" + m.name + "'");
    if (!v.is_scalar())
      throw DiagramError(a.loc(), "metric '" + m.name + "': an argument is not a number");
    args.push_back(v.scalar());
  }
  return args;
}

std::string Join(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// The metric's Scope and column exist in the compiled diagram.
void CheckMetricColumn(const SweepMetric& m, const CompiledDiagram& cd) {
  std::vector<std::string> scopes;
  for (size_t b = 0; b < cd.flat.blocks.size(); ++b) {
    if (!cd.flat.blocks[b].block->records_inputs()) continue;
    scopes.push_back(cd.flat.blocks[b].name);
    if (cd.flat.blocks[b].name != m.scope) continue;
    std::vector<std::string> columns = Recorder::ColumnNames(cd, static_cast<int>(b));
    for (const std::string& c : columns)
      if (c == m.column && c != "time") return;
    columns.erase(columns.begin());
    throw DiagramError(m.loc, "metric '" + m.name + "': Scope '" + m.scope + "' has no column '" +
                                  m.column + "' (columns: " + Join(columns) + ")");
  }
  throw DiagramError(m.loc, "metric '" + m.name + "': the diagram has no Scope '" + m.scope + "'" +
                                (scopes.empty() ? "" : " (Scopes: " + Join(scopes) + ")"));
}

// The files of `cd` that `worker` has not reported yet (every one, without a worker).
void ReportFiles(const CompiledDiagram& cd, SweepWorker* worker, RunResult* r) {
  for (const std::string& f : cd.flat.files_read) {
    if (worker != nullptr) {
      std::vector<std::string>& seen = worker->files_reported;
      if (std::find(seen.begin(), seen.end(), f) != seen.end()) continue;
      seen.push_back(f);
    }
    r->files_read.push_back(f);
  }
}

// The worker's Scope data, emptied, and its capture into them for `cd`: kept while the diagram
// has not been compiled anew since (`compiles`), because re-bound blocks have the structure of
// those they replaced (the same Scopes and columns); made anew otherwise.
void ReadyCapture(const CompiledDiagram& cd, long compiles, SweepWorker& w) {
  if (w.data && w.capture && w.captured == compiles) {
    for (ScopeData::Scope& s : w.data->mutable_scopes()) s.values.clear();
    w.capture->Rewind();
    return;
  }
  w.data = std::make_unique<ScopeData>();
  w.capture = std::make_unique<ScopeCapture>(cd, w.data.get());
  w.captured = compiles;
}

bool Keeps(KeepPolicy keep, RunStatus status) {
  if (keep == KeepPolicy::kAll) return status != RunStatus::kInvalid;
  return keep == KeepPolicy::kFailed && status == RunStatus::kFailed;
}

}  // namespace

const char* RunStatusName(RunStatus s) {
  switch (s) {
    case RunStatus::kOk:
      return "ok";
    case RunStatus::kStopped:
      return "stopped";
    case RunStatus::kFailed:
      return "failed";
    case RunStatus::kInvalid:
      return "invalid";
  }
  return "?";
}

SweepRunner::SweepRunner(const SweepFile& sweep)
    : sweep_(sweep), cache_(std::make_shared<DiagramFileCache>()) {
  for (const SweepMetric& m : sweep_.metrics) metric_args_ = metric_args_ || !m.args.empty();
}

CompileOptions SweepRunner::BaseOptions() const {
  CompileOptions options;
  options.simulation = sweep_.simulation;
  options.file_cache = cache_;
  return options;
}

void SweepRunner::Validate() {
  cache_->Load(sweep_.diagram, sweep_.diagram_loc);
  CheckSweepNames(sweep_, *cache_);
  CompileOptions options = BaseOptions();
  options.overrides = SetOverrides(sweep_);
  std::unique_ptr<CompiledDiagram> cd = CompileDiagramFile(sweep_.diagram, options);
  ValidateSettings(cd->settings(), cd->settings().loc);
  const std::vector<std::string> diagrams = cache_->Paths();
  for (const std::string& f : cd->flat.files_read)
    if (std::find(diagrams.begin(), diagrams.end(), f) == diagrams.end()) data_files_.push_back(f);
  for (const SweepMetric& m : sweep_.metrics) CheckMetricColumn(m, *cd);
  // The metrics' arguments evaluate over the names of run 0 (every run has the same names).
  if (sweep_.total_runs() > 0) {
    Workspace ws = MetricWorkspace(sweep_, MakeRunPoint(sweep_, 0));
    for (const SweepMetric& m : sweep_.metrics) MetricArgs(m, ws);
  }
}

std::vector<std::string> SweepRunner::InputPaths() const {
  std::vector<std::string> paths = cache_->Paths();
  for (const std::string& f : data_files_)
    if (std::find(paths.begin(), paths.end(), f) == paths.end()) paths.push_back(f);
  return paths;
}

RunResult SweepRunner::Run(long run, const volatile std::sig_atomic_t* interrupt,
                           SweepWorker* worker) const {
  RunResult r;
  r.run = run;
  const RunPoint point = MakeRunPoint(sweep_, run);
  SweepWorker own_worker;  // no worker: this run's own buffers, dropped at its end
  SweepWorker& w = worker ? *worker : own_worker;
  std::unique_ptr<CompiledDiagram> own;
  CompiledDiagram* cd = nullptr;
  std::unique_ptr<Simulator> sim;
  try {
    if (worker != nullptr) {
      if (!worker->diagram)
        worker->diagram = std::make_unique<RebindableDiagram>(sweep_.diagram, BaseOptions());
      cd = &worker->diagram->Bind(RunOverrides(sweep_, point));
    } else {
      CompileOptions options = BaseOptions();
      options.overrides = RunOverrides(sweep_, point);
      own = CompileDiagramFile(sweep_.diagram, options);
      cd = own.get();
    }
    ReportFiles(*cd, worker, &r);
    ReadyCapture(*cd, worker ? worker->diagram->compiles() : 0, w);
    RunOptions ro;
    ro.record = false;
    ro.interrupt = interrupt;
    ro.extra_sinks = {w.capture.get()};
    sim = std::make_unique<Simulator>(*cd, ro);
  } catch (const DiagramError& e) {
    r.status = RunStatus::kInvalid;
    r.message = e.what();
    r.metrics.assign(sweep_.metrics.size(), std::nullopt);
    return r;
  } catch (const std::bad_alloc&) {
    r.status = RunStatus::kInvalid;
    r.message = "out of memory while compiling the diagram";
    r.metrics.assign(sweep_.metrics.size(), std::nullopt);
    return r;
  }
  try {
    SimulationStats stats = sim->Run();
    r.status = stats.stopped_by_block ? RunStatus::kStopped : RunStatus::kOk;
    r.end_time = stats.final_time;
    r.steps = stats.steps;
  } catch (const SimulationError& e) {
    r.status = RunStatus::kFailed;
    r.end_time = e.time_sec();
    r.steps = sim->stats().steps;
    r.message = "simulation failed at t = " + FormatDouble(e.time_sec()) + ": " + e.what();
  } catch (const InterruptedError&) {
    throw;
  } catch (const std::exception& e) {
    r.status = RunStatus::kFailed;
    r.end_time = sim->stats().final_time;
    r.steps = sim->stats().steps;
    r.message = e.what();
  }
  ComputeMetrics(point, *w.data, &w, &r);
  if (Keeps(sweep_.keep, r.status)) {
    r.kept = std::move(w.data);
    w.capture.reset();
  }
  return r;
}

void SweepRunner::ComputeMetrics(const RunPoint& point, const ScopeData& data, SweepWorker* worker,
                                 RunResult* r) const {
  r->metrics.assign(sweep_.metrics.size(), std::nullopt);
  if (sweep_.metrics.empty()) return;
  // Only metrics with arguments need the run's names (parsed from their values).
  Workspace ws = metric_args_ ? MetricWorkspace(sweep_, point) : Workspace();
  for (size_t k = 0; k < sweep_.metrics.size(); ++k) {
    const SweepMetric& m = sweep_.metrics[k];
    const ScopeData::Scope* scope = data.Find(m.scope);
    // A value that changes the structure may leave a run without the column: an empty cell.
    const int c = scope ? scope->FindColumn(m.column) : -1;
    if (c < 1) continue;
    std::vector<double> args;
    try {
      args = MetricArgs(m, ws);
    } catch (const DiagramError&) {
      continue;
    }
    r->metrics[k] = ComputeMetric(m.function, scope->Column(0, &worker->time),
                                  scope->Column(c, &worker->column), args);
  }
}

namespace {

// row += "," + field, written so that GCC 12's -Wrestrict has no false alarm.
void AddField(std::string& row, const std::string& field) {
  row += ',';
  row += field;
}

}  // namespace

std::string SummaryHeader(const SweepFile& sweep) {
  std::string h = "run";
  for (const SweepAxis& a : sweep.grid) AddField(h, CsvField(a.name));
  for (const SweepDraw& d : sweep.draws) AddField(h, CsvField(d.name));
  h += ",status,end_time,steps";
  for (const SweepMetric& m : sweep.metrics) AddField(h, m.name);
  return h + "\n";
}

std::string SummaryRow(const SweepFile& sweep, const RunResult& r) {
  const RunPoint point = MakeRunPoint(sweep, r.run);
  std::string row = std::to_string(r.run);
  for (const YNode* v : point.grid_values) AddField(row, ValueField(*v));
  for (double d : point.drawn) AddField(row, FormatDouble(d));
  AddField(row, RunStatusName(r.status));
  if (r.status == RunStatus::kInvalid) {
    row += ",,";
  } else {
    AddField(row, FormatDouble(r.end_time));
    AddField(row, std::to_string(r.steps));
  }
  for (const std::optional<double>& m : r.metrics) AddField(row, m ? FormatDouble(*m) : "");
  return row + "\n";
}

std::string MessageRow(const RunResult& r) {
  if (r.status != RunStatus::kFailed && r.status != RunStatus::kInvalid) return "";
  return std::to_string(r.run) + "," + RunStatusName(r.status) + "," + CsvField(r.message) + "\n";
}

}  // namespace wiresim
