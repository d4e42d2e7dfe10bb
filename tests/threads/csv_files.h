// The CSVs a run wrote, read whole, so that the thread tests compare every thread's output
// with one reference byte for byte.
#pragma once

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace wiresim::thread_testing {

inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// name -> contents of every CSV in `dir`.
inline std::map<std::string, std::string> Csvs(const std::filesystem::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".csv")
      files[entry.path().filename().string()] = ReadFile(entry.path());
  return files;
}

}  // namespace wiresim::thread_testing
