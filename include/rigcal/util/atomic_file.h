// Atomic file output: content goes to a temporary file in the destination's
// folder, is flushed and fsync'ed, then renamed over the destination. A reader
// (or a crash, or a full disk) never sees a half-written file; on failure the
// previous file at `path`, if any, is left intact.
#pragma once

#include <string>

namespace rigcal {

// Writes `content` to `path` atomically. Throws InputError naming `path` when
// the folder is missing or not writable, or the disk is full.
void WriteFileAtomically(const std::string& path, const std::string& content);

// Reads a whole file; throws InputError naming `path` when it cannot be read.
std::string ReadFileToString(const std::string& path);

}  // namespace rigcal
