// The run record's text without yaml-cpp's emitter (engine/run_record.cc uses both).
//
// yaml-cpp decides for every scalar, keys included, whether it may be written plain by matching
// it against its regular expressions: 1.2 M of the 8 M instructions of a whole `wiresim run` of
// the TWBMR loop went there (README, "Start-up and the whole process"). A run record's scalars
// are nearly always words, paths and numbers, which need no quotes; this writer lays the record
// out exactly as the emitter does and gives up (returns false) on the first scalar it cannot
// prove plain, and the caller then uses the emitter. tests/run_record_text_test.cc checks that
// both give the same bytes.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "engine/run_record.h"

namespace wiresim::internal {

// Each file read with its SHA-256, as run.yaml's files: lists them.
using FileDigests = std::vector<std::pair<std::string, std::string>>;

// True when yaml-cpp 0.7 writes `s` plain in block and in flow context alike: a conservative
// test (letters, digits and `_./+-`, not a null word, not a lone `-`); false says nothing.
bool IsSurelyPlain(const std::string& s);

// The record's YAML, as yaml-cpp's emitter writes it, into *text; false (and *text unspecified)
// when some scalar might need quoting or escaping.
bool WritePlainRunRecord(const RunRecord& record, const FileDigests& files, std::string* text);

// The same by yaml-cpp's emitter, for any record.
std::string EmitRunRecord(const RunRecord& record, const FileDigests& files);

}  // namespace wiresim::internal
