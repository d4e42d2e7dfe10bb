// Replays fuzz inputs through run_fuzzer.cc's LLVMFuzzerTestOneInput without libFuzzer, so
// that the normal build (and its ctest) runs the regression corpus:
//   fuzz_replay FILE_OR_DIR...
// Each file is one input; a directory stands for the files in it, in name order. A crash or an
// unexpected exception ends the process, as under libFuzzer; the last line printed names the
// input that caused it.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv);
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
  LLVMFuzzerInitialize(&argc, &argv);
  std::vector<std::filesystem::path> inputs;
  for (int i = 1; i < argc; ++i) {
    std::filesystem::path p(argv[i]);
    if (std::filesystem::is_directory(p)) {
      std::vector<std::filesystem::path> files;
      for (const auto& e : std::filesystem::directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
      std::sort(files.begin(), files.end());
      inputs.insert(inputs.end(), files.begin(), files.end());
    } else {
      inputs.push_back(p);
    }
  }
  if (inputs.empty()) {
    std::cerr << "fuzz_replay: no inputs\n";
    return 2;
  }
  for (const auto& path : inputs) {
    std::cout << "replay " << path.filename().string() << std::endl;
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    const std::string bytes = s.str();
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  }
  std::cout << "fuzz_replay: " << inputs.size() << " inputs, no crash\n";
  return 0;
}
