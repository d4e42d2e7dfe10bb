// What a run says about itself, as Python objects: its events (the rows of events.csv) and its
// record (the fields of run.yaml). Both come from the engine's own writers, so they hold
// exactly what `wiresim run --events` writes.
#pragma once

#include <pybind11/pybind11.h>

#include <string>

#include "engine/event_log.h"

namespace wiresim::python {

// The events as a tuple of columns: (times, blocks, events, details), each a list.
pybind11::tuple EventsToPython(const EventLog& log);

// A YAML text (run.yaml's) as Python values: mappings as dicts, sequences as lists, plain
// scalars as bool, int, float (.inf, .nan included) or str, quoted scalars as str, null as None.
pybind11::object YamlToPython(const std::string& text);

}  // namespace wiresim::python
