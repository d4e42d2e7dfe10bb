// The Python bindings' native part, `wiresim._wiresim` (python/wiresim/__init__.py is the API
// people use): compile a diagram with --set style overrides, run it with the GIL released while
// it integrates, keep every Scope's rows in memory, linearize. A diagram error becomes the
// Python exception wiresim.DiagramError carrying file, line and column.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <csignal>

#include "engine/compiler.h"
#include "engine/simulator.h"
#include "python/scope_memory.h"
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

// Runs a diagram; a failure after the start is a status, as the command line's exit 1 is.
py::dict Run(const std::string& path, const std::vector<std::string>& sets,
             const py::dict& settings, const std::string& output_dir) {
  auto cd = Compile(path, sets);
  ApplySettings(cd->mutable_settings(), settings);
  ScopeMemory memory(*cd);
  RunOptions options;
  options.record = !output_dir.empty();
  if (options.record) options.output_dir = output_dir;
  options.extra_sinks.push_back(&memory);
  Simulator sim(*cd, options);
  SimulationStats stats;
  std::string status = "ok", message;
  double end_time = cd->settings().start_time;
  auto start = std::chrono::steady_clock::now();
  {
    py::gil_scoped_release release;  // other Python threads run while this one integrates
    try {
      stats = sim.Run();
      end_time = stats.final_time;
      if (stats.stopped_by_block) status = "stopped", message = stats.stop_message;
    } catch (const SimulationError& e) {
      status = "failed", message = e.what(), end_time = e.time_sec();
    } catch (const std::exception& e) {
      status = "failed", message = e.what();
    }
  }
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  py::dict result;
  result["status"] = status;
  result["message"] = message;
  result["end_time"] = end_time;
  result["stats"] = StatsToPython(stats, wall);
  result["scopes"] = ScopesToPython(memory);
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
}
