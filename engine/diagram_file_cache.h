// Diagram files read and parsed once, shared by every compile that names them.
//
// A sweep compiles its diagram once per run; re-reading and re-parsing the same YAML files for
// each run would cost more than many short runs themselves. A cache hands out the parsed file
// (immutable, shared) to every compile, from any thread.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "engine/diagram_file.h"

namespace wiresim {

class DiagramFileCache {
 public:
  // The parsed file at `path`, loading it on first use. Errors are those of LoadDiagramFile
  // (not cached: a file that failed to load is tried again next time).
  std::shared_ptr<const DiagramFile> Load(const std::string& path,
                                          const SourceLoc& referenced_from);
  // The paths loaded so far, sorted.
  std::vector<std::string> Paths() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const DiagramFile>> files_;
};

}  // namespace wiresim
