// `wiresim.sweep(...)`'s native part: the engine's sweep runner (the one `wiresim sweep` uses)
// on worker threads, each compiling the diagram once and re-binding it per run, with the GIL
// released while the runs go on.
#pragma once

#include <pybind11/pybind11.h>

#include <string>

namespace wiresim::python {

// Carries out every run of the sweep file at `path` on `jobs` threads (0: one per core).
// Returns {"summary": the text of summary.csv, "messages": the text of messages.csv}, byte for
// byte what `wiresim sweep` writes; with `output_dir` it also writes that directory as the
// command line does (summary.csv, messages.csv, runs/<i>/ of `keep`, inputs.sha256).
// A sweep file or diagram invalid before any run raises DiagramError; Ctrl-C (a Python signal
// handler raising) stops the runs and propagates.
pybind11::dict Sweep(const std::string& path, int jobs, const std::string& output_dir);

}  // namespace wiresim::python
