// Atomic file output: content goes to a temporary file in the destination's
// folder, is flushed and fsync'ed, then renamed over the destination. A reader
// (or a crash, or a full disk) never sees a half-written file; on failure the
// previous file at `path`, if any, is left intact.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace rigcal {

// Writes `content` to `path` atomically. Throws InputError naming `path` when
// the folder is missing or not writable, or the disk is full.
void WriteFileAtomically(const std::string& path, const std::string& content);

// Writes several files as one output: every {path, content} goes to its own
// temporary file first; only when all of them are written and fsync'ed are
// they renamed into place, in the order given. When any write fails (full
// disk, unwritable folder) every temporary is removed and no destination is
// touched, so an earlier set of outputs survives complete, never half old,
// half new. Throws InputError as WriteFileAtomically.
void WriteFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files);

// Replaces the files `files` ({name, content}; names are plain file names) of folder
// `dir` as one set, and removes the names in `remove`: readers see the old set or the new
// one, never a mix, whenever the process stops. How: a staging folder beside `dir` gets
// hard links of everything else in `dir` (the user's files and folders stay, with their
// inodes) and the new files, fsync'ed; then one renameat2(RENAME_EXCHANGE) swaps the two
// folders and the old one is removed. Everything written is registered for removal on
// SIGINT/SIGTERM (rigcal/util/cleanup.h). Where that cannot work (`dir` is a mount point,
// the file system has no hard links or no exchange, or `dir` holds more than 1000
// entries), each file is replaced atomically on its own (WriteFilesAtomically) and the
// removals follow; returns false then. Throws InputError as WriteFilesAtomically.
bool CommitOutputSet(const std::string& dir,
                     const std::vector<std::pair<std::string, std::string>>& files,
                     const std::vector<std::string>& remove = {});

// Reads a whole file; throws InputError naming `path` when it cannot be read.
std::string ReadFileToString(const std::string& path);

}  // namespace rigcal
