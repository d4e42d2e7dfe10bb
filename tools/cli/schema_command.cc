// `wiresim schema [--sweep]`: a JSON Schema (draft 2020-12) of the diagram file, generated from
// the block registry so that it lists exactly the types and parameters of this build, or of the
// sweep file. Editors use it for completion and checking as the user types (docs/format.md,
// section 5); docs/schema/ holds the output, and a test fails when it drifts.
//
// The schema checks the shape of a file: keys, block types, parameter names, the kinds of
// values and the texts of a fixed list. What needs the compiler (widths, expressions, names in
// connections) stays with `wiresim check`.
#include <iostream>
#include <nlohmann/json.hpp>

#include "engine/block_registry.h"
#include "engine/structural_blocks.h"
#include "tools/cli/commands.h"

namespace wiresim::cli {

namespace {

using Json = nlohmann::ordered_json;

constexpr const char* kDraft = "https://json-schema.org/draft/2020-12/schema";
constexpr const char* kIdentifier = "^[A-Za-z_][A-Za-z0-9_]*$";
// A name as --set takes it: NAME, BLOCK.PARAM, SUB.BLOCK.PARAM.
constexpr const char* kDottedName = "^[A-Za-z_][A-Za-z0-9_]*(\\.[A-Za-z_][A-Za-z0-9_]*)*$";
// SOURCE -> DEST, DEST...: each end is `block` or `block.port`.
constexpr const char* kConnection =
    "^\\s*[A-Za-z_][A-Za-z0-9_]*(\\.[A-Za-z_][A-Za-z0-9_]*)?\\s*->\\s*"
    "[A-Za-z_][A-Za-z0-9_]*(\\.[A-Za-z_][A-Za-z0-9_]*)?"
    "(\\s*,\\s*[A-Za-z_][A-Za-z0-9_]*(\\.[A-Za-z_][A-Za-z0-9_]*)?)*\\s*$";

Json Ref(const std::string& def) { return {{"$ref", "#/$defs/" + def}}; }

// The shapes of values (diagram format, "Values"): a string is an expression.
Json ValueDefs() {
  Json defs;
  defs["scalar"] = {{"description", "a number, or an expression over the workspace"},
                    {"type", {"number", "string"}}};
  defs["integer"] = {{"description", "a whole number, or an expression that gives one"},
                     {"type", {"integer", "string"}}};
  defs["vector"] = {{"description", "a list of numbers (a scalar is a vector of one)"},
                    {"anyOf", {Ref("scalar"), {{"type", "array"}, {"items", Ref("scalar")}}}}};
  defs["matrix"] = {
      {"description", "a list of equal-length rows (a scalar or a vector is accepted)"},
      {"anyOf",
       {Ref("vector"),
        {{"type", "array"}, {"items", {{"type", "array"}, {"items", Ref("scalar")}}}}}}};
  defs["value"] = {{"description", "a number, an expression, a boolean, or a list of values"},
                   {"anyOf",
                    {{{"type", {"number", "string", "boolean"}}},
                     {{"type", "array"}, {"items", Ref("value")}}}}};
  defs["workspace"] = {{"type", "object"},
                       {"propertyNames", {{"pattern", kIdentifier}}},
                       {"additionalProperties", Ref("value")}};
  defs["names_or_count"] = {
      {"description", "a list of port names, or a count n meaning in1..inn"},
      {"anyOf",
       {{{"type", "array"}, {"items", {{"type", "string"}, {"pattern", kIdentifier}}}},
        {{"type", "integer"}, {"minimum", 1}, {"maximum", 10000}},
        {{"type", "string"}}}}};
  return defs;
}

// The shape of a parameter's value, by its kind.
Json KindSchema(const ParamSpec& p) {
  switch (p.kind) {
    case ParamKind::kScalar:
      return Ref("scalar");
    case ParamKind::kInteger:
      return Ref("integer");
    case ParamKind::kBool:
      return {{"type", "boolean"}};
    case ParamKind::kVector:
      return Ref("vector");
    case ParamKind::kMatrix:
    case ParamKind::kNumeric:
      return Ref("matrix");
    case ParamKind::kText: {
      Json text = {{"type", "string"}};
      if (!p.choices.empty()) text["enum"] = p.choices;
      return text;
    }
    case ParamKind::kNamesOrCount:
      return Ref("names_or_count");
    case ParamKind::kMapping:
      return Ref("workspace");
  }
  return Json::object();
}

// The catalogue's line about a parameter, for an editor's hover, then its shape.
Json ParamSchema(const ParamSpec& p) {
  std::string about = p.description;
  if (!p.unit.empty()) about += " [" + p.unit + "]";
  if (p.required)
    about += " (required)";
  else if (!p.default_value.empty())
    about += " (default " + p.default_value + ")";
  Json s = {{"description", about}};
  s.update(KindSchema(p));
  return s;
}

// One block type's entry: `type` and its parameters, nothing else.
Json BlockSchema(const BlockTypeInfo& info) {
  Json properties;
  properties["type"] = {{"const", info.name}};
  Json required = {"type"};
  for (const ParamSpec& p : info.params) {
    properties[p.name] = ParamSchema(p);
    if (p.required) required.push_back(p.name);
  }
  return {{"description", info.description},
          {"type", "object"},
          {"properties", properties},
          {"required", required},
          {"additionalProperties", false}};
}

// Any block: `type` picks the schema of that type (if/then gives each type's own messages).
Json AnyBlockSchema(const std::vector<const BlockTypeInfo*>& types) {
  Json names = Json::array(), cases = Json::array();
  for (const BlockTypeInfo* info : types) {
    names.push_back(info->name);
    cases.push_back(
        {{"if", {{"properties", {{"type", {{"const", info->name}}}}}, {"required", {"type"}}}},
         {"then", Ref(info->name)}});
  }
  return {{"type", "object"},
          {"required", {"type"}},
          {"properties",
           {{"type", {{"description", "the block type (wiresim blocks)"}, {"enum", names}}}}},
          {"allOf", cases}};
}

// The `simulation:` mapping. These keys must stay those the engine accepts: a test compares
// them with the engine's own list of known keys.
Json SimulationSchema() {
  Json p;
  p["start_time"] = {{"description", "s (default 0)"}, {"$ref", "#/$defs/scalar"}};
  p["stop_time"] = {{"description", "s (default 10)"}, {"$ref", "#/$defs/scalar"}};
  p["solver"] = {{"description", "bdf and adams: CVODE, variable step; rk4, euler: fixed step"},
                 {"enum", {"bdf", "adams", "rk4", "euler"}}};
  p["rel_tol"] = {{"description", "relative tolerance (default 1e-6)"}, {"$ref", "#/$defs/scalar"}};
  p["abs_tol"] = {{"description", "absolute tolerance (default 1e-8)"}, {"$ref", "#/$defs/scalar"}};
  p["max_step"] = {
      {"description", "largest variable step: auto = (stop_time - start_time)/50, a number, .inf"},
      {"$ref", "#/$defs/scalar"}};
  p["step"] = {{"description", "fixed step of rk4 and euler (default 1e-3)"},
               {"$ref", "#/$defs/scalar"}};
  p["output_interval"] = {{"description", "spacing of the Scope rows (default 0.01)"},
                          {"$ref", "#/$defs/scalar"}};
  p["algebraic_loops"] = {{"description", "solve (Newton) or error"}, {"enum", {"solve", "error"}}};
  p["linear_solver"] = {
      {"description", "Newton's linear solver under bdf and adams (default auto)"},
      {"enum", {"auto", "dense", "band", "sparse"}}};
  p["max_consecutive_zero_crossings"] = {
      {"description", "zero crossings in a row with no time between that fail the run"},
      {"$ref", "#/$defs/integer"}};
  return {{"type", "object"}, {"properties", p}, {"additionalProperties", false}};
}

Json DiagramSchema() {
  RegisterStructuralBlocks();
  std::vector<const BlockTypeInfo*> types = BlockRegistry::Global().All();
  Json defs = ValueDefs();
  defs["simulation"] = SimulationSchema();
  defs["block"] = AnyBlockSchema(types);
  for (const BlockTypeInfo* info : types) defs[info->name] = BlockSchema(*info);
  Json properties;
  properties["wiresim"] = {{"description", "the format version"}, {"const", 1}};
  properties["name"] = {{"type", "string"}, {"pattern", kIdentifier}};
  properties["description"] = {{"type", "string"}};
  properties["parameters"] = Ref("workspace");
  properties["simulation"] = Ref("simulation");
  properties["blocks"] = {{"type", "object"},
                          {"propertyNames", {{"pattern", kIdentifier}}},
                          {"additionalProperties", Ref("block")}};
  properties["connections"] = {
      {"type", "array"},
      {"items",
       {{"type", "string"},
        {"pattern", kConnection},
        {"description", "SOURCE -> DEST[, DEST...]; an end is block or block.port"}}}};
  return {{"$schema", kDraft},
          {"title", "wiresim diagram, format version 1"},
          {"description", "Generated by `wiresim schema` from the block registry."},
          {"type", "object"},
          {"properties", properties},
          {"required", {"wiresim", "blocks"}},
          {"additionalProperties", false},
          {"$defs", defs}};
}

Json SweepDefs() {
  Json defs = ValueDefs();
  defs["simulation"] = SimulationSchema();
  defs["overrides"] = {{"type", "object"},
                       {"propertyNames", {{"pattern", kDottedName}}},
                       {"additionalProperties", Ref("value")}};
  defs["linspace"] = {{"description", "from + (to - from) k / (count - 1), k = 0 .. count - 1"},
                      {"type", "object"},
                      {"properties",
                       {{"from", Ref("scalar")},
                        {"to", Ref("scalar")},
                        {"count", {{"type", "integer"}, {"minimum", 1}}}}},
                      {"required", {"from", "to", "count"}},
                      {"additionalProperties", false}};
  Json pair = {{"type", "array"}, {"items", Ref("scalar")}, {"minItems", 2}, {"maxItems", 2}};
  defs["distribution"] = {
      {"description", "uniform: [a, b], integer: [a, b], normal: [mean, standard deviation]"},
      {"type", "object"},
      {"properties", {{"uniform", pair}, {"integer", pair}, {"normal", pair}}},
      {"minProperties", 1},
      {"maxProperties", 1},
      {"additionalProperties", false}};
  return defs;
}

Json SweepSchema() {
  const char* metric =
      "^\\s*(final|initial|min|max|max_abs|mean|rms|integral|integral_abs|integral_square|at|"
      "settling_time|crossing_time)\\s*\\(.*\\)\\s*$";
  Json p;
  p["wiresim_sweep"] = {{"description", "the sweep format version"}, {"const", 1}};
  p["diagram"] = {{"description", "the diagram, relative to this file"}, {"type", "string"}};
  p["description"] = {{"type", "string"}};
  p["simulation"] = Ref("simulation");
  p["set"] = Ref("overrides");
  p["grid"] = {
      {"description", "the cartesian product, the last name varying fastest"},
      {"type", "object"},
      {"propertyNames", {{"pattern", kDottedName}}},
      {"additionalProperties",
       {{"anyOf",
         {Ref("linspace"), {{"type", "array"}, {"minItems", 1}, {"items", Ref("value")}}}}}}};
  p["random"] = {{"type", "object"},
                 {"properties",
                  {{"runs", {{"type", "integer"}, {"minimum", 1}}},
                   {"seed", {{"type", "integer"}}},
                   {"draw",
                    {{"type", "object"},
                     {"propertyNames", {{"pattern", kDottedName}}},
                     {"additionalProperties", Ref("distribution")}}}}},
                 {"required", {"runs"}},
                 {"additionalProperties", false}};
  p["metrics"] = {{"type", "object"},
                  {"propertyNames", {{"pattern", kIdentifier}}},
                  {"additionalProperties", {{"type", "string"}, {"pattern", metric}}}};
  p["keep"] = {{"description", "per-run Scope CSVs kept"}, {"enum", {"none", "failed", "all"}}};
  return {{"$schema", kDraft},
          {"title", "wiresim sweep, format version 1"},
          {"description", "Generated by `wiresim schema --sweep`."},
          {"type", "object"},
          {"properties", p},
          {"required", {"wiresim_sweep", "diagram"}},
          {"additionalProperties", false},
          {"$defs", SweepDefs()}};
}

}  // namespace

int Schema(bool sweep) {
  std::cout << (sweep ? SweepSchema() : DiagramSchema()).dump(2) << "\n";
  return 0;
}

}  // namespace wiresim::cli
