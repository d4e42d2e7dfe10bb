#include "engine/diagram_file_cache.h"

namespace wiresim {

std::shared_ptr<const DiagramFile> DiagramFileCache::Load(const std::string& path,
                                                          const SourceLoc& referenced_from) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = files_.find(path); it != files_.end()) return it->second;
  }
  // Parsed outside the lock: two threads may both parse a new file; the first one kept wins.
  auto file = std::make_shared<const DiagramFile>(LoadDiagramFile(path, referenced_from));
  std::lock_guard<std::mutex> lock(mutex_);
  return files_.emplace(path, std::move(file)).first->second;
}

std::vector<std::string> DiagramFileCache::Paths() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> paths;
  for (const auto& [path, file] : files_) paths.push_back(path);
  return paths;
}

}  // namespace wiresim
