#include "engine/run_record_text.h"

#include <string_view>

#include "engine/value.h"

namespace wiresim::internal {

namespace {

// Appends the record's lines as yaml-cpp's emitter lays out a block mapping with two-space
// indentation; `ok` turns false on the first scalar that might not be written plain.
class PlainWriter {
 public:
  explicit PlainWriter(std::string* text) : text_(*text) { text_.clear(); }
  bool ok() const { return ok_; }

  void Scalar(const std::string& s) {
    ok_ = ok_ && IsSurelyPlain(s);
    text_ += s;
  }
  // "key: value" at `indent`.
  void Field(int indent, const char* key, const std::string& value) {
    Key(indent, key);
    text_ += ' ';
    Scalar(value);
    text_ += '\n';
  }
  // "key:" alone on its line: a block collection follows.
  void Key(int indent, const std::string& key) {
    text_.append(static_cast<size_t>(indent), ' ');
    Scalar(key);
    text_ += ':';
  }
  void Raw(std::string_view s) { text_ += s; }
  // A double-quoted scalar, only where nothing needs escaping.
  void Quoted(const std::string& s) {
    for (char c : s) ok_ = ok_ && c >= 0x20 && c < 0x7f && c != '"' && c != '\\';
    text_ += '"';
    text_ += s;
    text_ += '"';
  }

 private:
  std::string& text_;
  bool ok_ = true;
};

// A parameter's value in flow style: 2, [1, 3], [[1, 0], [0, 1]].
void FlowValue(PlainWriter& w, const Value& v) {
  if (v.is_scalar()) return w.Scalar(FormatDouble(v.scalar()));
  auto row = [&w](auto&& at, int n) {
    w.Raw("[");
    for (int i = 0; i < n; ++i) {
      if (i > 0) w.Raw(", ");
      w.Scalar(FormatDouble(at(i)));
    }
    w.Raw("]");
  };
  if (v.is_vector()) return row([&v](int i) { return v.vector()(i); }, v.size());
  const Eigen::MatrixXd& m = v.matrix();
  w.Raw("[");
  for (int r = 0; r < m.rows(); ++r) {
    if (r > 0) w.Raw(", ");
    row([&m, r](int c) { return m(r, c); }, static_cast<int>(m.cols()));
  }
  w.Raw("]");
}

void Settings(PlainWriter& w, const SimulationSettings& s) {
  w.Raw("simulation:\n");
  w.Field(2, "start_time", FormatDouble(s.start_time));
  w.Field(2, "stop_time", FormatDouble(s.stop_time));
  w.Field(2, "solver", SolverName(s.solver));
  w.Field(2, "rel_tol", FormatDouble(s.rel_tol));
  w.Field(2, "abs_tol", FormatDouble(s.abs_tol));
  w.Field(2, "max_step", MaxStepText(s));
  w.Field(2, "max_step_in_force", FormatDouble(s.MaxStepLimit()));
  w.Field(2, "step", FormatDouble(s.step));
  w.Field(2, "output_interval", FormatDouble(s.output_interval));
  w.Field(2, "algebraic_loops", s.algebraic_loops == LoopPolicy::kSolve ? "solve" : "error");
  w.Field(2, "max_consecutive_zero_crossings", std::to_string(s.max_consecutive_zero_crossings));
}

void Statistics(PlainWriter& w, const SimulationStats& st) {
  w.Raw("statistics:\n");
  w.Field(2, "steps", std::to_string(st.steps));
  w.Field(2, "rhs_evaluations", std::to_string(st.rhs_evaluations));
  w.Field(2, "events", std::to_string(st.events));
  w.Field(2, "zero_crossings", std::to_string(st.zero_crossings));
  w.Field(2, "start_time", FormatDouble(st.start_time));
  w.Field(2, "final_time", FormatDouble(st.final_time));
  w.Field(2, "stopped_by_block", st.stopped_by_block ? "true" : "false");
  if (st.stopped_by_block) w.Field(2, "stop_message", st.stop_message);
}

}  // namespace

bool IsSurelyPlain(const std::string& s) {
  if (s.empty() || s == "-" || s == "~" || s == "null" || s == "Null" || s == "NULL") return false;
  for (char c : s) {
    bool word = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    if (!word && c != '_' && c != '.' && c != '/' && c != '+' && c != '-') return false;
  }
  return true;
}

bool WritePlainRunRecord(const RunRecord& r, const FileDigests& files, std::string* text) {
  const FlatDiagram& flat = r.diagram->flat;
  PlainWriter w(text);
  w.Field(0, "wiresim", WiresimVersion());
  w.Field(0, "diagram", flat.path);
  w.Raw(files.empty() ? "files:\n  []\n" : "files:\n");
  for (const auto& [path, digest] : files) {
    w.Raw("  - ");
    w.Field(0, "path", path);
    w.Field(4, "sha256", digest);
  }
  w.Raw(r.sets.empty() ? "set:\n  []\n" : "set:\n");
  for (const std::string& s : r.sets) {
    w.Raw("  - ");
    w.Quoted(s);
    w.Raw("\n");
  }
  w.Raw(flat.parameters.empty() ? "parameters:\n  {}\n" : "parameters:\n");
  for (const auto& [name, value] : flat.parameters) {
    w.Key(2, name);
    w.Raw(" ");
    FlowValue(w, value);
    w.Raw("\n");
  }
  Settings(w, r.diagram->settings());
  Statistics(w, r.stats);
  w.Field(0, "status", RunStatusWord(r.exit_status));
  w.Field(0, "exit_status", std::to_string(r.exit_status));
  if (!r.failure.empty()) w.Field(0, "failure", r.failure);
  return w.ok();
}

}  // namespace wiresim::internal
