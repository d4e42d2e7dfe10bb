// `wiresim report DIR`: DIR/report.html, one page about a finished run that needs no server and
// no network: the compiled diagram drawn by Graphviz, every Scope as a zoomable uPlot chart,
// the facts of run.yaml and the events of events.csv. Everything is inlined: the page's script
// and uPlot (tools/cli/web/, compiled in), the diagram's SVG and the Scope data as JSON.
#include <yaml-cpp/yaml.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "engine/compiler.h"
#include "engine/value.h"
#include "tools/cli/commands.h"
#include "tools/cli/inspect_text.h"
#include "tools/cli/run_outputs.h"
#include "tools/cli/web_assets.h"

namespace wiresim::cli {

namespace {

namespace fs = std::filesystem;

constexpr size_t kMaxPointsPerScope = 20000;  // more rows are thinned, and the page says so
constexpr size_t kMaxEventRows = 5000;

std::string Html(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// A JSON string that is also safe inside <script> ("</" cannot close it).
std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\')
      out += std::string("\\") + c;
    else if (c == '/')
      out += "\\/";
    else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else
      out += c;
  }
  return out + "\"";
}

// {"name": ..., "columns": [...], "data": [[time...], [col...]...]}, NaN and infinities as null.
std::string ScopeJson(const std::string& name, const ScopeTable& t, size_t stride) {
  std::ostringstream j;
  j << "{\"name\":" << JsonString(name) << ",\"columns\":[";
  for (size_t c = 0; c < t.columns.size(); ++c) j << (c ? "," : "") << JsonString(t.columns[c]);
  j << "],\"data\":[";
  auto column = [&](const std::vector<double>& v) {
    j << "[";
    for (size_t r = 0; r < v.size(); r += stride)
      j << (r ? "," : "") << (std::isfinite(v[r]) ? FormatDouble(v[r]) : "null");
    j << "]";
  };
  column(t.time);
  for (const std::vector<double>& v : t.values) j << ",", column(v);
  j << "]}";
  return j.str();
}

// The diagram a run used: --diagram, else run.yaml's `diagram` (a path, or a mapping's `file`).
std::string DiagramOfRun(const std::string& dir, const std::string& given) {
  if (!given.empty()) return given;
  try {
    YAML::Node run = YAML::LoadFile(dir + "/run.yaml");
    YAML::Node d = run["diagram"];
    std::string path = d.IsScalar()             ? d.as<std::string>()
                       : d.IsMap() && d["file"] ? d["file"].as<std::string>()
                                                : "";
    if (path.empty() || fs::exists(path)) return path;
    return fs::exists(fs::path(dir) / path) ? (fs::path(dir) / path).string() : path;
  } catch (const std::exception&) {
    return "";
  }
}

// The compiled diagram as inline SVG through `dot -Tsvg`, or a note saying why not.
std::string DiagramSvg(const std::string& diagram) {
  if (diagram.empty())
    return "<p class=\"muted\">No diagram: give <code>--diagram FILE</code> (or run.yaml "
           "names it).</p>";
  std::string dot;
  try {
    auto cd = CompileDiagramFile(diagram, CompileOptions{});
    dot = DiagramDot(*cd);
  } catch (const std::exception& e) {
    return "<pre>" + Html(e.what()) + "</pre>";
  }
  fs::path dot_file =
      fs::temp_directory_path() / ("wiresim-report-" + std::to_string(::getpid()) + ".dot");
  std::ofstream(dot_file) << dot;
  std::string svg;
  if (FILE* pipe = popen(("dot -Tsvg '" + dot_file.string() + "' 2>/dev/null").c_str(), "r")) {
    char buf[65536];
    for (size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) svg.append(buf, n);
    pclose(pipe);
  }
  fs::remove(dot_file);
  size_t start = svg.find("<svg");
  if (start == std::string::npos)
    return "<p class=\"muted\">Graphviz (<code>dot</code>) is not installed; the diagram in "
           "DOT:</p><pre>" +
           Html(dot) + "</pre>";
  return "<div class=\"diagram\">" + svg.substr(start) + "</div>";
}

// One row per leaf of run.yaml, named by its path ("statistics.steps"); lists as flow text.
void FlattenYaml(const YAML::Node& node, const std::string& path, std::ostringstream& rows) {
  if (node.IsMap()) {
    for (const auto& kv : node)
      FlattenYaml(
          kv.second,
          path.empty() ? kv.first.as<std::string>() : path + "." + kv.first.as<std::string>(),
          rows);
    return;
  }
  // In flow style throughout (a list of mappings, such as `files`, on one line): the
  // Flow manipulator alone styles only the outermost collection of a node.
  YAML::Node styled = YAML::Clone(node);
  styled.SetStyle(YAML::EmitterStyle::Flow);
  YAML::Emitter flow;
  flow << styled;
  rows << "<tr><th>" << Html(path) << "</th><td>" << Html(flow.c_str()) << "</td></tr>\n";
}

std::string RunFacts(const std::string& dir) {
  const std::string path = dir + "/run.yaml";
  if (!fs::exists(path)) return "<p class=\"muted\">No run.yaml in this directory.</p>";
  try {
    std::ostringstream rows;
    FlattenYaml(YAML::LoadFile(path), "", rows);
    return "<table>\n" + rows.str() + "</table>";
  } catch (const std::exception& e) {
    return "<pre>" + Html(e.what()) + "</pre>";
  }
}

std::string EventsTable(const std::string& dir) {
  std::vector<std::vector<std::string>> rows = ReadCsvRows(dir + "/events.csv");
  if (rows.empty())
    return "<p class=\"muted\">No events.csv (run with <code>--events</code> to log them).</p>";
  std::ostringstream t;
  t << "<p>" << rows.size() - 1 << " events"
    << (rows.size() - 1 > kMaxEventRows ? ", the first " + std::to_string(kMaxEventRows) + " shown"
                                        : "")
    << ".</p>\n<table id=\"events\">\n";
  for (size_t r = 0; r < rows.size() && r <= kMaxEventRows; ++r) {
    t << "<tr>";
    for (const std::string& cell : rows[r])
      t << (r == 0 ? "<th>" : "<td>") << Html(cell) << (r == 0 ? "</th>" : "</td>");
    t << "</tr>\n";
  }
  return t.str() + "</table>";
}

// The Scope sections (their chart containers) and the JSON their charts are drawn from.
void ScopeSections(const std::string& dir, std::ostringstream& html, std::string* json) {
  std::vector<fs::path> csvs = ScopeCsvs(dir);
  *json = "{\"scopes\":[";
  if (csvs.empty()) html << "<p class=\"muted\">No Scope CSV in this directory.</p>\n";
  for (size_t i = 0; i < csvs.size(); ++i) {
    ScopeTable table = ReadScopeCsv(csvs[i].string());
    size_t stride = 1 + table.time.size() / kMaxPointsPerScope;
    html << "<div class=\"scope\"><h3>" << Html(csvs[i].stem().string())
         << " <span class=\"muted\">(" << table.time.size() << " rows"
         << (stride > 1 ? ", every " + std::to_string(stride) + "th drawn" : "")
         << ")</span></h3><div id=\"scope-" << i << "\"></div></div>\n";
    if (i > 0) *json += ",";
    *json += ScopeJson(csvs[i].stem().string(), table, stride);
  }
  *json += "]}";
}

std::string Page(const std::string& dir, const std::string& diagram) {
  std::ostringstream html;
  const std::string title = diagram.empty() ? dir : fs::path(diagram).stem().string();
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       << "<title>wiresim report: " << Html(title) << "</title>\n<style>\n"
       << WebAsset("uplot/uPlot.min.css") << "\n"
       << WebAsset("report.css") << "</style>\n"
       << "</head>\n<body>\n<h1>" << Html(title) << "</h1>\n<p class=\"muted\">Run directory "
       << Html(dir) << (diagram.empty() ? "" : ", diagram " + Html(diagram))
       << ". Drag on a chart to zoom, double-click to zoom out, click a legend entry to hide "
          "its series.</p>\n<pre id=\"errors\"></pre>\n";
  html << "<h2>Diagram</h2>\n" << DiagramSvg(diagram) << "\n<h2>Scopes</h2>\n";
  std::string json;
  ScopeSections(dir, html, &json);
  html << "<h2>Run</h2>\n" << RunFacts(dir) << "\n<h2>Events</h2>\n" << EventsTable(dir) << "\n";
  html << "<script type=\"application/json\" id=\"scope-data\">" << json << "</script>\n"
       << "<script>\n"
       << WebAsset("uplot/uPlot.iife.min.js") << "\n</script>\n<script>\n"
       << WebAsset("report.js") << "</script>\n</body>\n</html>\n";
  return html.str();
}

}  // namespace

int Report(const std::string& dir, const std::string& diagram) {
  if (!fs::is_directory(dir)) {
    std::cerr << "wiresim: error: '" << dir << "' is not a directory (the -o DIR of a run)\n";
    return 2;
  }
  const std::string out = (fs::path(dir) / "report.html").string();
  std::ofstream file(out);
  file << Page(dir, DiagramOfRun(dir, diagram));
  if (!file.flush()) {
    std::cerr << "wiresim: error: cannot write " << out << "\n";
    return 2;
  }
  std::cout << out << "\n";
  return 0;
}

}  // namespace wiresim::cli
