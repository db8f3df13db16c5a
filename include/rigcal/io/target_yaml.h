// Reading and writing target.yaml (README, "Conventions", Kalibr-compatible).
//
// Accepted forms:
//  1. One target, Kalibr keys:
//       target_type: 'aprilgrid'            target_type: 'checkerboard'
//       tagCols: 6                          targetCols: 8
//       tagRows: 6                          targetRows: 6
//       tagSize: 0.088                      rowSpacingMeters: 0.04
//       tagSpacing: 0.3                     colSpacingMeters: 0.04
//     yac's snake_case spellings tag_rows, tag_cols, tag_size, tag_spacing and
//     tag_id_offset are accepted as aliases of tagRows, tagCols, tagSize,
//     tagSpacing and tagIdOffset; giving both spellings of one key is an error.
//     Optional keys: id (board id, default 0) and, for AprilGrids, tagIdOffset
//     (id of tag 0, default 0).
//  2. Several boards: a top-level `targets:` list (and no other top-level key),
//     each entry a mapping as in 1 that must also give `id`.
//
// Validation is strict. Every problem throws one rigcal::InputError whose
// file() is the path, field() the key (e.g. "targets[1].tagSize") and
// problem() what is expected (with the YAML line where known):
// YAML syntax errors (yaml-cpp's line and column), missing keys, unknown keys
// (the message lists the accepted keys; Kalibr has no other target keys, and
// keys of other tools such as `codeOffset` are rejected rather than silently
// ignored), duplicate keys, wrong types (text where a number is expected,
// 3.5 where an integer is expected), sizes that are not positive, lengths
// (tagSize, rowSpacingMeters, colSpacingMeters) above 2 m, which are taken
// for millimetres or centimetres by mistake (`tagSize: 88`; an integer number
// of metres such as `tagSize: 1` is valid), fewer than
// 2 rows or columns, unsupported target types (e.g. Kalibr's circlegrid),
// duplicate board ids and overlapping tag id ranges.
#pragma once

#include <string>

#include "rigcal/board/board.h"

namespace rigcal {

// Reads the target file at `path`. Throws InputError as described above, and
// when the file cannot be read.
TargetSet ReadTargetYaml(const std::string& path);

// Same, from YAML text; `source_name` is used as the file name in errors.
TargetSet ParseTargetYaml(const std::string& yaml_text, const std::string& source_name);

// Serialises `targets`: the plain Kalibr form when it holds one board with id 0
// and tag id offset 0, otherwise a `targets:` list. Numbers are written with
// enough digits to read back bit-exact. CheckError when `targets` is empty.
std::string TargetYamlToString(const TargetSet& targets);

// Writes TargetYamlToString(targets) to `path` atomically (WriteFileAtomically);
// throws InputError when the file cannot be written.
void WriteTargetYaml(const std::string& path, const TargetSet& targets);

}  // namespace rigcal
