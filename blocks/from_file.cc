// FromFile (blocks.md version 2): a time series read from a CSV with a header row, so that the
// CSV one run's Scope writes can drive another run.
//
//   FromFile --> out (width: the number of columns)
//
// The row in force is a mode: the last row whose time is at or before t, changed only at
// major steps, and every file time inside the run is a time event, so the solver lands on
// each sample and a step never straddles a kink (linear) or a jump (zoh, or two rows at one
// time). Within a step the output is that row's segment, evaluated at t.
#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "blocks/csv_table.h"
#include "blocks/kit.h"
#include "engine/block.h"
#include "engine/block_registry.h"
#include "engine/params.h"
#include "engine/value.h"

namespace wiresim {
namespace {

class FromFile : public Block {
 public:
  explicit FromFile(const BlockParams& p) {
    const std::string& rel = p.Text("file");
    if (rel.empty()) throw ParamError("file", "must name a CSV file");
    const std::filesystem::path base = std::filesystem::path(p.diagram_path()).parent_path();
    const std::string what = "FromFile '" + p.block_name() + "'";
    CsvTable table = ReadCsvTable((base / rel).lexically_normal().string(), what);
    p.NoteFileRead(table.path);
    linear_ = p.Text("interpolation") == "linear";
    hold_ = p.Text("extrapolation") == "hold";
    const std::string& time_name = p.Text("time_column");
    const int tc = table.Find(time_name);
    if (tc < 0) throw ParamError("time_column", "no column '" + time_name + "' in " + table.path);
    time_ = table.columns[tc];
    if (time_.empty()) throw ParamError("file", table.path + " has a header but no rows");
    CheckTimes(table, tc);
    SelectColumns(p, table, tc);
    DeclareOutput("out", static_cast<int>(values_.size()));
    DeclareSampleTime(SampleTime::Continuous());
  }

  std::unique_ptr<BlockRunData> NewRunData() const override { return std::make_unique<Run>(); }

  void Start(Context& ctx) const override { ctx.data<Run>().row = RowAt(ctx.time()); }

  bool UpdateModes(Context& ctx) const override {
    const long row = RowAt(ctx.time());
    long& in_force = ctx.data<Run>().row;
    const bool changed = row != in_force;
    in_force = row;
    return changed;
  }

  double NextTimeEvent(const Context& ctx) const override {
    auto next = std::upper_bound(time_.begin(), time_.end(), ctx.time());
    return next == time_.end() ? kInfinity : *next;
  }

  void CalcOutputs(Context& ctx) const override {
    std::span<double> y = ctx.output(0);
    const double t = ctx.time();
    const long last = static_cast<long>(time_.size()) - 1;
    const long row = ctx.data<Run>().row;
    for (size_t c = 0; c < values_.size(); ++c) {
      const std::vector<double>& v = values_[c];
      if (row < 0) {
        y[c] = hold_ ? v.front() : 0;
      } else if (row == last) {
        y[c] = hold_ || t <= time_[last] ? v[last] : 0;
      } else if (!linear_) {
        y[c] = v[row];
      } else {
        const double t0 = time_[row], t1 = time_[row + 1];
        y[c] = v[row] + (v[row + 1] - v[row]) * (t - t0) / (t1 - t0);
      }
    }
  }

 private:
  struct Run : BlockRunData {
    long row = -1;  // the row in force, a mode
  };

  // The last row whose time is at or before t (-1 before the first): of two rows at one time,
  // the second, which holds from that instant.
  long RowAt(double t) const {
    return static_cast<long>(std::upper_bound(time_.begin(), time_.end(), t) - time_.begin()) - 1;
  }

  void CheckTimes(const CsvTable& table, int tc) const {
    for (size_t r = 1; r < time_.size(); ++r) {
      const SourceLoc at{table.path, table.lines[r], tc + 1};
      if (time_[r] < time_[r - 1])
        throw DiagramError(at, "time goes back: " + FormatDouble(time_[r]) + " after " +
                                   FormatDouble(time_[r - 1]));
      if (r >= 2 && time_[r] == time_[r - 1] && time_[r] == time_[r - 2])
        throw DiagramError(at, "three rows at time " + FormatDouble(time_[r]) +
                                   " (two rows may share a time: a jump)");
    }
  }

  void SelectColumns(const BlockParams& p, const CsvTable& table, int tc) {
    if (!p.IsSet("columns")) {
      for (size_t c = 0; c < table.header.size(); ++c)
        if (static_cast<int>(c) != tc) values_.push_back(table.columns[c]);
    } else {
      for (const std::string& name : p.Names("columns")) {
        const int c = table.Find(name);
        if (c < 0) {
          std::string known;
          for (const std::string& h : table.header) known += (known.empty() ? "" : ", ") + h;
          throw ParamError(
              "columns", "no column '" + name + "' in " + table.path + " (it has: " + known + ")");
        }
        values_.push_back(table.columns[c]);
      }
    }
    if (values_.empty()) throw ParamError("columns", "no data column to output");
  }

  std::vector<double> time_;
  std::vector<std::vector<double>> values_;  // per output element, per row
  bool linear_ = true, hold_ = true;
};

BlockTypeInfo FromFileInfo() {
  return kit::Describe<FromFile>(
      {.name = "FromFile",
       .family = "Sources",
       .description =
           "A time series from a CSV file with a header row (a Scope's CSV is one), relative to "
           "the diagram: `columns` lists the header names to output (default: every column but "
           "the time). Times must not decrease; two rows may share a time (a jump: the second "
           "holds from that instant). Between rows: linear interpolation, or zoh (the last row's "
           "values); before the first and after the last row: hold the first/last values, or "
           "zero. Every file time inside the run is a time event. A bad cell or a time going "
           "back is an error located in the CSV (line and field).",
       .params = {{.name = "file",
                   .kind = ParamKind::kText,
                   .required = true,
                   .description = "the CSV file, relative to the diagram"},
                  {.name = "columns",
                   .kind = ParamKind::kNamesOrCount,
                   .default_value = "[]",
                   .description =
                       "header names of the columns to output (default: all but the time column)"},
                  {.name = "time_column",
                   .kind = ParamKind::kText,
                   .default_value = "time",
                   .description = "header name of the time column"},
                  kit::ChoiceParam("interpolation", {"linear", "zoh"}, "between rows"),
                  kit::ChoiceParam("extrapolation", {"hold", "zero"},
                                   "before the first and after the last row")},
       .outputs = {
           {.name = "out", .width = "number of columns", .description = "the columns at t"}}});
}

}  // namespace

WIRESIM_REGISTER_BLOCK(FromFileInfo);

}  // namespace wiresim
