#include "engine/scope_data.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "engine/compiled_diagram.h"
#include "engine/evaluator.h"
#include "engine/recorder.h"
#include "engine/value.h"

namespace wiresim {

int ScopeData::Scope::FindColumn(const std::string& column) const {
  for (size_t c = 0; c < columns.size(); ++c)
    if (columns[c] == column) return static_cast<int>(c);
  return -1;
}

std::span<const double> ScopeData::Scope::Column(int c, std::vector<double>* out) const {
  const size_t n = columns.size(), count = rows();
  out->resize(count);
  for (size_t r = 0; r < count; ++r) (*out)[r] = values[r * n + static_cast<size_t>(c)];
  return *out;
}

int ScopeData::AddScope(std::string name, std::vector<std::string> columns) {
  scopes_.push_back({std::move(name), std::move(columns), {}});
  return static_cast<int>(scopes_.size()) - 1;
}

void ScopeData::AppendRow(int scope, double t, std::span<const double> values) {
  std::vector<double>& v = scopes_[scope].values;
  v.push_back(t);
  v.insert(v.end(), values.begin(), values.end());
}

const ScopeData::Scope* ScopeData::Find(const std::string& name) const {
  for (const Scope& s : scopes_)
    if (s.name == name) return &s;
  return nullptr;
}

void ScopeData::WriteCsv(const std::string& dir) const {
  std::filesystem::create_directories(dir);
  for (const Scope& s : scopes_) {
    std::string text;
    for (size_t c = 0; c < s.columns.size(); ++c) text += (c ? "," : "") + s.columns[c];
    text += '\n';
    const size_t n = s.columns.size();
    for (size_t r = 0; r < s.rows(); ++r) {
      for (size_t c = 0; c < n; ++c) {
        if (c) text += ',';
        text += FormatDouble(s.values[r * n + c]);
      }
      text += '\n';
    }
    const std::string path = (std::filesystem::path(dir) / (s.name + ".csv")).string();
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno));
  }
}

ScopeCapture::ScopeCapture(const CompiledDiagram& cd, ScopeData* out) : out_(out) {
  for (size_t b = 0; b < cd.flat.blocks.size(); ++b) {
    const Block& block = *cd.flat.blocks[b].block;
    if (!block.records_inputs()) continue;
    const int scope =
        out_->AddScope(cd.flat.blocks[b].name, Recorder::ColumnNames(cd, static_cast<int>(b)));
    size_t width = 0;
    for (const InputPort& in : block.inputs()) width += static_cast<size_t>(in.width);
    sources_.push_back({static_cast<int>(b), block.record_decimation(), scope,
                        static_cast<int>(block.inputs().size()), width, -kInfinity});
  }
}

void ScopeCapture::Rewind() {
  for (Source& s : sources_) s.last_time = -kInfinity;
}

void ScopeCapture::Record(const Evaluator& ev, double t, long grid_index, bool force) {
  for (Source& s : sources_) {
    if (!force && grid_index % s.decimation != 0) continue;
    if (t <= s.last_time) continue;  // never two rows at one instant, as in the CSV
    s.last_time = t;
    // Straight into the scope's rows (a sweep worker keeps their capacity from run to run).
    std::vector<double>& v = out_->mutable_scopes()[static_cast<size_t>(s.scope)].values;
    const size_t at = v.size();
    v.resize(at + 1 + s.width);
    double* p = v.data() + at;
    const double* const end = v.data() + v.size();
    *p++ = t;
    for (int i = 0; i < s.ports; ++i) {
      const std::span<const double> in = ev.input(s.block, i);
      if (in.size() > static_cast<size_t>(end - p))
        throw std::logic_error("ScopeCapture: an input wider than its compiled width");
      // Most Scope inputs are scalars: a copy loop's vector set-up would cost more than the copy.
      if (in.size() == 1) {
        *p++ = in[0];
      } else {
        std::memcpy(p, in.data(), in.size() * sizeof(double));
        p += in.size();
      }
    }
    if (p != end) throw std::logic_error("ScopeCapture: an input narrower than its compiled width");
  }
}

}  // namespace wiresim
