// The Python bindings' native part, `wiresim._wiresim` (python/wiresim/__init__.py is the API
// people use): compile a diagram with --set style overrides, run it with the GIL released while
// it integrates, keep every Scope's rows, the events and the run record in memory, linearize,
// run a sweep (python/sweep_binding.cc). A diagram error becomes the
// Python exception wiresim.DiagramError carrying file, line and column.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <memory>

#include "engine/compiler.h"
#include "engine/event_log.h"
#include "engine/output_folder.h"
#include "engine/run_record.h"
#include "engine/simulator.h"
#include "python/python_signals.h"
#include "python/run_facts.h"
#include "python/scope_memory.h"
#include "python/sweep_binding.h"
#include "tools/analysis/linearize.h"

namespace py = pybind11;

namespace wiresim::python {

namespace {

std::unique_ptr<CompiledDiagram> Compile(const std::string& path,
                                         const std::vector<std::string>& sets) {
  CompileOptions options;
  options.sets = sets;
  return CompileDiagramFile(path, options);
}

// Simulation settings given as keyword arguments (stop_time=5, solver="rk4").
void ApplySettings(SimulationSettings& s, const py::dict& settings) {
  SourceLoc here{"python", 0, 0};
  for (const auto& [key_object, value] : settings) {
    const std::string key = py::str(key_object);
    if (key == "solver") {
      if (!ParseSolverName(py::str(value), &s.solver))
        throw DiagramError(here, "unknown solver '" + std::string(py::str(value)) +
                                     "' (known: bdf, adams, rk4, euler)");
      continue;
    }
    double x = value.cast<double>();
    if (key == "start_time")
      s.start_time = x;
    else if (key == "stop_time")
      s.stop_time = x;
    else if (key == "rel_tol")
      s.rel_tol = x;
    else if (key == "abs_tol")
      s.abs_tol = x;
    else if (key == "max_step")
      s.max_step = x;
    else if (key == "step")
      s.step = x;
    else if (key == "output_interval")
      s.output_interval = x;
    else
      throw DiagramError(here, "unknown simulation setting '" + key +
                                   "' (known: start_time, stop_time, solver, rel_tol, abs_tol, "
                                   "max_step, step, output_interval)");
  }
  ValidateSettings(s, here);
}

py::dict ScopesToPython(const ScopeMemory& memory) {
  py::dict scopes;
  for (const ScopeRows& s : memory.scopes()) {
    const py::ssize_t cols = static_cast<py::ssize_t>(s.columns.size());
    const py::ssize_t rows = cols ? static_cast<py::ssize_t>(s.values.size()) / cols : 0;
    py::array_t<double> data({rows, cols});
    std::copy(s.values.begin(), s.values.end(), data.mutable_data());
    scopes[py::str(s.name)] = py::make_tuple(s.columns, data);
  }
  return scopes;
}

py::dict StatsToPython(const SimulationStats& st, double wall) {
  py::dict d;
  d["steps"] = st.steps;
  d["rhs_evaluations"] = st.rhs_evaluations;
  d["events"] = st.events;
  d["zero_crossings"] = st.zero_crossings;
  d["start_time"] = st.start_time;
  d["final_time"] = st.final_time;
  d["wall_seconds"] = wall;
  return d;
}

// A simulation's outcome, in the terms of the command line: a failure after the start is a
// status (its exit 1), not an exception.
struct Outcome {
  SimulationStats stats;
  std::string status = "ok", message;
  double end_time = 0;
  double wall = 0;
};

// Simulates without the GIL, so other Python threads run while this one integrates. An
// interrupt (Ctrl-C, seen by `signals`) is rethrown by the caller once it holds the GIL.
Outcome Simulate(Simulator& sim, double start_time) {
  Outcome o;
  o.end_time = start_time;
  auto start = std::chrono::steady_clock::now();
  py::gil_scoped_release release;
  try {
    o.stats = sim.Run();
    o.end_time = o.stats.final_time;
    if (o.stats.stopped_by_block) o.status = "stopped", o.message = o.stats.stop_message;
  } catch (const SimulationError& e) {
    o.status = "failed", o.message = e.what(), o.end_time = e.time_sec();
    o.stats = sim.stats();
  } catch (const InterruptedError& e) {
    o.status = "interrupted", o.end_time = e.time_sec();
  } catch (const std::exception& e) {
    o.status = "failed", o.message = e.what();
    o.stats = sim.stats();
  }
  o.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return o;
}

// With an output directory, the files `wiresim run -o DIR --events` leaves there besides the
// CSVs (which the recorder wrote): events.csv through the engine's own writer, and run.yaml.
void WriteRunFiles(const std::string& dir, const EventLog& events, const std::string& record) {
  {
    EventLog file(dir + "/events.csv");
    for (const EventRecord& e : events.records()) file.Add(e.time, e.block, e.event, e.detail);
    file.Flush();
  }
  const std::string path = dir + "/run.yaml";
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << record;
  if (!out.flush()) throw std::runtime_error("cannot write '" + path + "'");
}

// Runs a diagram: its Scopes, events and run record, and (with output_dir) the files.
py::dict Run(const std::string& path, const std::vector<std::string>& sets,
             const py::dict& settings, const std::string& output_dir) {
  auto cd = Compile(path, sets);
  ApplySettings(cd->mutable_settings(), settings);
  ScopeMemory memory(*cd);
  EventLog events;  // in memory
  RunOptions options;
  std::shared_ptr<OutputFolderLock> lock;
  options.record = !output_dir.empty();
  if (options.record) {
    options.output_dir = output_dir;
    lock = OutputFolderLock::Acquire(output_dir);  // as the command line: one run per folder
  }
  options.extra_sinks.push_back(&memory);
  options.event_log = &events;
  PythonSignals signals;
  options.interrupt = signals.flag();
  options.progress = [&signals](double) { signals.Check(); };
  auto sim = std::make_unique<Simulator>(*cd, options);
  const Outcome o = Simulate(*sim, cd->settings().start_time);
  sim.reset();  // the recorder renames the CSVs into place (an interrupted run's rows too)
  signals.Rethrow();
  const std::string record = RunRecordYaml({cd.get(), sets, o.stats, o.status == "failed" ? 1 : 0,
                                            o.status == "failed" ? o.message : ""});
  if (options.record) WriteRunFiles(output_dir, events, record);
  py::dict result;
  result["status"] = o.status;
  result["message"] = o.message;
  result["end_time"] = o.end_time;
  result["stats"] = StatsToPython(o.stats, o.wall);
  result["scopes"] = ScopesToPython(memory);
  result["events"] = EventsToPython(events);
  result["record"] = YamlToPython(record);
  result["record_yaml"] = record;
  return result;
}

py::dict Linearize(const std::string& path, const std::vector<std::string>& sets) {
  auto cd = Compile(path, sets);
  analysis::Linearization lin = analysis::LinearizeDiagram(*cd);
  py::dict d;
  d["A"] = lin.A, d["B"] = lin.B, d["C"] = lin.C, d["D"] = lin.D;
  d["states"] = lin.states, d["inputs"] = lin.inputs, d["outputs"] = lin.outputs;
  return d;
}

py::dict Check(const std::string& path, const std::vector<std::string>& sets) {
  auto cd = Compile(path, sets);
  ValidateSettings(cd->settings(), cd->settings().loc);
  py::dict d;
  std::vector<std::string> blocks;
  for (const FlatBlock& b : cd->flat.blocks) blocks.push_back(b.name);
  d["name"] = cd->flat.name;
  d["blocks"] = blocks;
  d["states"] = cd->StateNames();
  d["stop_time"] = cd->settings().stop_time;
  return d;
}

}  // namespace

}  // namespace wiresim::python

PYBIND11_MODULE(_wiresim, m) {
  using namespace wiresim::python;
  m.doc() = "wiresim's native module; use the `wiresim` package.";
  static py::exception<wiresim::DiagramError> diagram_error(m, "DiagramError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const wiresim::DiagramError& e) {
      // An instance of the exception type, with the location as attributes.
      py::object error = py::handle(diagram_error.ptr())(e.what());
      error.attr("file") = e.loc().file.empty() ? py::none() : py::object(py::str(e.loc().file));
      error.attr("line") = e.loc().line;
      error.attr("column") = e.loc().column;
      error.attr("message") = e.message();
      PyErr_SetObject(diagram_error.ptr(), error.ptr());
    }
  });
  m.def("run", &Run, py::arg("path"), py::arg("sets"), py::arg("settings"), py::arg("output_dir"));
  m.def("linearize", &Linearize, py::arg("path"), py::arg("sets"));
  m.def("check", &Check, py::arg("path"), py::arg("sets"));
  m.def("sweep", &Sweep, py::arg("path"), py::arg("jobs"), py::arg("output_dir"));
}
