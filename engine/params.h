// Block parameters: what a block type declares it accepts, and the evaluated values it gets.
#pragma once

#include <algorithm>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/value.h"
#include "engine/yaml_tree.h"

namespace wiresim {

class Workspace;

enum class ParamKind {
  kScalar,        // one number
  kInteger,       // a whole number (an order, a count, a width)
  kBool,          // true / false
  kVector,        // a list of numbers (a scalar is accepted as a vector of one)
  kMatrix,        // a list of equal-length lists (a scalar or a vector is accepted, see Value)
  kNumeric,       // scalar, vector or matrix: the block decides (Gain, Constant)
  kText,          // taken as written (Sum's signs, Fcn's expr, a file name)
  kNamesOrCount,  // a list of names, or a count n meaning in1..inn (Scope's inputs)
  kMapping,       // a YAML mapping handed over as is (Subsystem's parameters)
};

// One parameter a block type accepts. `default_text` is how the default reads in the catalogue;
// the default itself is `default_value` (parsed as YAML) unless `required`.
// Every field has a default, so that a designated initializer names only what it sets:
//   {.name = "upper", .default_value = ".inf", .description = "...", .allow_non_finite = true}
struct ParamSpec {
  std::string name{};
  ParamKind kind = ParamKind::kScalar;
  std::string default_value{};  // YAML text; empty with required = true
  bool required = false;
  std::string unit{};  // "s", "rad/s", "" for none
  std::string description{};
  bool allow_non_finite = false;  // .inf allowed (limits)
  // kText only: the texts allowed (a mode or a method); empty allows any text. The compiler
  // rejects any other text, located; `wiresim schema` lists them as an enumeration.
  std::vector<std::string> choices = {};
};

// The evaluated parameters of one block, as its constructor sees them.
class BlockParams {
 public:
  BlockParams() = default;
  BlockParams(std::string block_name, const Workspace* workspace)
      : block_name_(std::move(block_name)), workspace_(workspace) {}

  const std::string& block_name() const { return block_name_; }
  // The diagram file that holds the block: a block's own data files (FromFile's CSV) are
  // relative to it, as a Subsystem's `file` is.
  const std::string& diagram_path() const { return diagram_path_; }
  void set_diagram_path(std::string path) { diagram_path_ = std::move(path); }
  // The workspace of the diagram file that holds the block (Fcn evaluates names in it). It lives
  // only while the block is being constructed: copy what you need, keep no pointer.
  const Workspace& workspace() const { return *workspace_; }
  // A block that reads a file of its own (FromFile's CSV) names it here, so that run.yaml
  // lists it with its SHA-256 among the files the run read (diagram-format.md). `path` as
  // the block opened it (relative to the working directory, like the diagram paths).
  void NoteFileRead(const std::string& path) const {
    if (files_read_ != nullptr &&
        std::find(files_read_->begin(), files_read_->end(), path) == files_read_->end())
      files_read_->push_back(path);
  }
  void set_files_read(std::vector<std::string>* files_read) { files_read_ = files_read; }

  double Scalar(const std::string& name) const;
  int Integer(const std::string& name) const;
  bool Bool(const std::string& name) const;
  Eigen::VectorXd Vector(const std::string& name) const;
  Eigen::MatrixXd Matrix(const std::string& name) const;
  const Value& Numeric(const std::string& name) const;
  const std::string& Text(const std::string& name) const;
  const std::vector<std::string>& Names(const std::string& name) const;
  const YNode& Mapping(const std::string& name) const;
  // True when the diagram wrote the parameter (false: the default was used).
  bool IsSet(const std::string& name) const;

  // Filled by the compiler.
  void SetNumeric(const std::string& name, Value v) { numeric_[name] = std::move(v); }
  void SetText(const std::string& name, std::string v) { text_[name] = std::move(v); }
  void SetNames(const std::string& name, std::vector<std::string> v) {
    names_[name] = std::move(v);
  }
  void SetMapping(const std::string& name, YNode v) { mapping_[name] = std::move(v); }
  void SetBool(const std::string& name, bool v) { bool_[name] = v; }
  void MarkSet(const std::string& name) { set_.push_back(name); }

 private:
  [[noreturn]] void Missing(const std::string& name) const;

  std::string block_name_;
  std::vector<std::string>* files_read_ = nullptr;  // the flattened diagram's list
  std::string diagram_path_;
  const Workspace* workspace_ = nullptr;
  std::map<std::string, Value> numeric_;
  std::map<std::string, std::string> text_;
  std::map<std::string, std::vector<std::string>> names_;
  std::map<std::string, YNode> mapping_;
  std::map<std::string, bool> bool_;
  std::vector<std::string> set_;
};

}  // namespace wiresim
