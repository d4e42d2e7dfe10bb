// engine/run_record_text.cc writes run.yaml without yaml-cpp's emitter: its text must be the
// emitter's byte for byte, for every diagram of the repository and for records that exercise
// each part (sets, matrix and empty parameters, failures, a Stop block's message), and it must
// hand over to the emitter whenever a scalar could need quotes.
#include <gtest/gtest.h>

#include <filesystem>

#include "engine/compiler.h"
#include "engine/run_record_text.h"
#include "engine/sha256.h"
#include "tests/test_util.h"

namespace wiresim::internal {
namespace {

namespace fs = std::filesystem;

// The record's text both ways; false when the plain writer declined.
bool SameAsEmitter(const RunRecord& r, const FileDigests& files) {
  std::string plain;
  if (!WritePlainRunRecord(r, files, &plain)) return false;
  EXPECT_EQ(plain, EmitRunRecord(r, files));
  return true;
}

SimulationStats SomeStats(bool stopped, const std::string& message) {
  SimulationStats st;
  st.steps = 242;
  st.rhs_evaluations = 382;
  st.events = 3;
  st.zero_crossings = 1;
  st.start_time = 0.5;
  st.final_time = 1e-7;
  st.stopped_by_block = stopped;
  st.stop_message = message;
  return st;
}

TEST(RunRecordText, EveryRepositoryDiagramAsTheEmitterWritesIt) {
  int plain = 0, compiled = 0;
  for (const char* dir : {"diagrams", "diagrams/examples", "bench"}) {
    for (const auto& entry : fs::directory_iterator(fs::path(testing::SourceDir()) / dir)) {
      if (entry.path().extension() != ".yaml") continue;
      std::unique_ptr<CompiledDiagram> cd;
      try {
        cd = CompileDiagramFile(entry.path().string(), {});
      } catch (const DiagramError&) {
        continue;  // sweep files and the like
      }
      ++compiled;
      FileDigests files;
      for (const std::string& f : cd->flat.files_read) files.emplace_back(f, "00ff");
      plain += SameAsEmitter({cd.get(), {}, SomeStats(false, ""), 0, ""}, files);
      SameAsEmitter({cd.get(), {"Kp=3", "den=[1, 3]"}, SomeStats(true, "done"), 130, ""}, files);
      SameAsEmitter({cd.get(), {}, {}, 1, "step_size_too_small"}, {});
    }
  }
  EXPECT_GT(compiled, 20);
  EXPECT_EQ(plain, compiled);  // these need no quotes: the fast path is the one taken
}

TEST(RunRecordText, MatrixVectorAndEmptyParameters) {
  const std::string dir = testing::TempDir();
  const std::string path = testing::Write(dir, "m.yaml", R"(wiresim: 1
parameters:
  k: -2.5
  v: [1, 1e-300, -0.125]
  m: [[1, 2, 3], [4, 5, 6]]
  inf_gain: .inf
blocks:
  c: {type: Constant, value: k}
  scope: {type: Scope}
connections:
  - c -> scope
)");
  auto cd = CompileDiagramFile(path, {});
  ASSERT_TRUE(SameAsEmitter({cd.get(), {"k=-2.5"}, SomeStats(false, ""), 0, ""},
                            {{path, "2b45"}, {path + "x", "c0de"}}));
}

TEST(RunRecordText, DeclinesWhatMightNeedQuotes) {
  for (const char* s :
       {"",      "-",     "~",           "null", "NULL",    "a b",  "a: b", "#x", "x#",
        "it's",  "[1]",   "{a}",         "*ref", "&anchor", "!tag", "%x",   "@x", "`x",
        "\"q\"", "tab\t", "caf\xc3\xa9", "a,b",  "?x",      "|x",   ">x"})
    EXPECT_FALSE(IsSurelyPlain(s)) << s;
  for (const char* s : {"bdf", "1e-06", "-0.5", "+1", ".inf", "-inf", "nan", "a/b_c.yaml", "0.1.0",
                        "true", "no", "x-y", "../d/p.yaml"})
    EXPECT_TRUE(IsSurelyPlain(s)) << s;
}

TEST(RunRecordText, WhatItDeclinesTheEmitterWrites) {
  const std::string dir = testing::TempDir();
  const std::string path = testing::Write(dir, "my diagram.yaml", testing::LagDiagram(1));
  auto cd = CompileDiagramFile(path, {});
  std::string text;
  EXPECT_FALSE(WritePlainRunRecord({cd.get(), {}, {}, 0, ""}, {}, &text));  // the space
  auto plain_cd = CompileDiagramFile(testing::Write(dir, "d.yaml", testing::LagDiagram(1)), {});
  for (const RunRecord& r : {RunRecord{plain_cd.get(), {"say=\"hi\""}, {}, 0, ""},
                             RunRecord{plain_cd.get(), {}, {}, 1, "CVODE failed: t = 0.5"},
                             RunRecord{plain_cd.get(), {}, SomeStats(true, "x: reached"), 0, ""}})
    EXPECT_FALSE(WritePlainRunRecord(r, {}, &text));
  // And RunRecordYaml, which falls back, gives the emitter's text.
  RunRecord failed{plain_cd.get(), {}, {}, 1, "CVODE failed: t = 0.5"};
  FileDigests files;
  for (const std::string& f : plain_cd->flat.files_read) files.emplace_back(f, Sha256OfFile(f));
  EXPECT_EQ(RunRecordYaml(failed), EmitRunRecord(failed, files));
}

}  // namespace
}  // namespace wiresim::internal
