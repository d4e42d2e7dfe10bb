#include "python/run_facts.h"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace py = pybind11;

namespace wiresim::python {

namespace {

// A plain scalar as YAML 1.2's core schema reads it; what is no number or boolean stays text.
py::object PlainScalar(const std::string& s) {
  if (s == "true" || s == "false") return py::bool_(s == "true");
  if (s.empty() || s == "~" || s == "null") return py::none();
  long long integer = 0;
  auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), integer);
  if (error == std::errc() && end == s.data() + s.size()) return py::int_(integer);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (s == ".inf" || s == "+.inf") return py::float_(kInf);
  if (s == "-.inf") return py::float_(-kInf);
  if (s == ".nan") return py::float_(std::nan(""));
  char* stop = nullptr;
  const double x = std::strtod(s.c_str(), &stop);
  if (stop == s.c_str() + s.size() && std::isfinite(x)) return py::float_(x);
  return py::str(s);
}

py::object NodeToPython(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      py::dict d;
      for (const auto& kv : node) d[py::str(kv.first.as<std::string>())] = NodeToPython(kv.second);
      return d;
    }
    case YAML::NodeType::Sequence: {
      py::list l;
      for (const auto& item : node) l.append(NodeToPython(item));
      return l;
    }
    case YAML::NodeType::Scalar:
      // yaml-cpp tags a quoted scalar "!": it is text whatever it looks like.
      return node.Tag() == "!" ? py::object(py::str(node.Scalar())) : PlainScalar(node.Scalar());
    default:
      return py::none();
  }
}

}  // namespace

py::tuple EventsToPython(const EventLog& log) {
  py::list times, blocks, events, details;
  for (const EventRecord& r : log.records()) {
    times.append(r.time);
    blocks.append(r.block);
    events.append(r.event);
    details.append(r.detail);
  }
  return py::make_tuple(times, blocks, events, details);
}

py::object YamlToPython(const std::string& text) { return NodeToPython(YAML::Load(text)); }

}  // namespace wiresim::python
