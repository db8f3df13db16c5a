// Temporaries that must not outlive an interrupted run: files and folders registered here
// are removed (unlink / rmdir, newest first) when SIGINT or SIGTERM arrives, and the
// process then exits with 128 + the signal number (130, 143), as shells report it.
//
// The handler does only async-signal-safe work on a fixed table; registering and
// unregistering are cheap and may be called from any thread.
#pragma once

#include <string>

namespace rigcal {

// Installs the SIGINT and SIGTERM handlers (idempotent).
void InstallCleanupOnSignal();

// Registers `path` (a file, or an empty-at-the-end folder when `folder`) for removal on a
// signal; returns a handle for UnregisterCleanup, or -1 when the table is full (the path is
// then not cleaned up on a signal, which is never an error).
int RegisterCleanup(const std::string& path, bool folder = false);
void UnregisterCleanup(int handle);

// RAII: registers on construction, unregisters on destruction (it does not remove the path).
class ScopedCleanup {
 public:
  explicit ScopedCleanup(const std::string& path, bool folder = false)
      : handle_(RegisterCleanup(path, folder)) {}
  ~ScopedCleanup() { UnregisterCleanup(handle_); }
  ScopedCleanup(const ScopedCleanup&) = delete;
  ScopedCleanup& operator=(const ScopedCleanup&) = delete;

 private:
  int handle_;
};

}  // namespace rigcal
