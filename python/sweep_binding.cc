#include "python/sweep_binding.h"

#include <algorithm>
#include <map>
#include <optional>
#include <thread>
#include <vector>

#include "engine/sweep_executor.h"
#include "engine/sweep_output.h"
#include "engine/sweep_runner.h"
#include "python/python_signals.h"

namespace py = pybind11;

namespace wiresim::python {

namespace {

// The rows of every run, in run order whatever order the runs finished in.
struct SummaryText {
  std::map<long, std::string> summary, messages;

  void Add(const RunResult& r, const SweepFile& sweep) {
    summary[r.run] = SummaryRow(sweep, r);
    messages[r.run] = MessageRow(r);
  }
  py::dict ToPython(const SweepFile& sweep) const {
    std::string s = SummaryHeader(sweep), m = "run,status,message\n";
    for (const auto& [run, row] : summary) s += row;
    for (const auto& [run, row] : messages) m += row;
    py::dict d;
    d["summary"] = s;
    d["messages"] = m;
    return d;
  }
};

}  // namespace

py::dict Sweep(const std::string& path, int jobs, const std::string& output_dir) {
  const SweepFile sweep = LoadSweepFile(path);
  SweepRunner runner(sweep);
  runner.Validate();
  if (jobs <= 0) jobs = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::optional<SweepOutput> output;
  if (!output_dir.empty()) {
    output.emplace(sweep, output_dir, [](long) { return true; });
    output->Begin();
    output->WriteDigests(runner.InputPaths());
  }
  std::vector<long> runs(static_cast<size_t>(sweep.total_runs()));
  for (size_t i = 0; i < runs.size(); ++i) runs[i] = static_cast<long>(i);

  SummaryText text;
  PythonSignals signals;
  ExecuteOptions options;
  options.jobs = jobs;
  // As `wiresim sweep`: each worker thread compiles the diagram once and re-binds it per run
  // (SweepWorker, engine/rebind.h), which the summary does not show but the run time does.
  options.rebind = true;
  options.interrupt = signals.flag();
  options.tick = [&signals] { signals.Check(); };
  {
    py::gil_scoped_release release;  // the workers and this thread run without the GIL
    ExecuteRuns(runner, runs, options, [&](RunResult r) {
      text.Add(r, sweep);
      if (output) output->Add(r);
    });
    if (output) {
      output->Finish();
      // Diagram files a run's values named (a grid over a subsystem's file) were read too.
      output->WriteDigests(runner.InputPaths());
    }
  }
  signals.Rethrow();
  return text.ToPython(sweep);
}

}  // namespace wiresim::python
