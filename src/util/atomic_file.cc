#include "rigcal/util/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <filesystem>
#include <map>
#include <set>
#include <mutex>
#include <sstream>
#include <vector>

#include "rigcal/util/cleanup.h"
#include "rigcal/util/error.h"
#include "rigcal/util/option_names.h"

namespace rigcal {

namespace {

// Temporaries being written, with their signal-cleanup handles (rigcal/util/cleanup.h).
std::mutex g_temporaries_mutex;
std::map<std::string, int> g_temporaries;

void TrackTemporary(const std::string& tmp_path) {
  const int handle = RegisterCleanup(tmp_path);
  std::lock_guard<std::mutex> lock(g_temporaries_mutex);
  g_temporaries[tmp_path] = handle;
}

void ForgetTemporary(const std::string& tmp_path) {
  std::lock_guard<std::mutex> lock(g_temporaries_mutex);
  auto it = g_temporaries.find(tmp_path);
  if (it == g_temporaries.end()) return;
  UnregisterCleanup(it->second);
  g_temporaries.erase(it);
}

void RemoveTemporary(const std::string& tmp_path) {
  std::remove(tmp_path.c_str());
  ForgetTemporary(tmp_path);
}

// Writes all of `content` to `fd` (retrying short writes and EINTR); false with errno set.
bool WriteAll(int fd, const std::string& content) {
  const char* data = content.data();
  size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += n;
    left -= static_cast<size_t>(n);
  }
  return true;
}

// Writes `content` to a new temporary file next to `path`, flushed to disk
// and made 0644; returns its name. On failure nothing is left behind.
std::string WriteTemporary(const std::string& path, const std::string& content) {
  std::string tmpl = path + ".tmp.XXXXXX";
  std::vector<char> name(tmpl.begin(), tmpl.end());
  name.push_back('\0');
  const int fd = mkstemp(name.data());
  if (fd < 0) {
    throw InputError(path, "", std::string("cannot create output file (") + std::strerror(errno) +
                                   "); check that the folder exists and is writable");
  }
  const std::string tmp_path(name.data());
  TrackTemporary(tmp_path);
  auto fail = [&](const char* what) {
    const int err = errno;
    ::close(fd);
    RemoveTemporary(tmp_path);
    throw InputError(path, "", std::string(what) + " (" + std::strerror(err) +
                                   "); free disk space or choose another " + OptionName("WriteFilesAtomically::dir") +
                                   " folder");
  };
  if (!WriteAll(fd, content)) fail("cannot write output file");
  if (::fsync(fd) != 0) fail("cannot flush output file");
  // mkstemp creates 0600; results are meant to be shared like any other file.
  ::fchmod(fd, 0644);
  if (::close(fd) != 0) {
    const int err = errno;
    RemoveTemporary(tmp_path);
    throw InputError(path, "", std::string("cannot close output file (") + std::strerror(err) +
                                   "); free disk space or choose another " + OptionName("WriteFilesAtomically::dir") +
                                   " folder");
  }
  return tmp_path;
}

void Rename(const std::string& tmp_path, const std::string& path) {
  if (std::rename(tmp_path.c_str(), path.c_str()) != 0) {
    const int err = errno;
    RemoveTemporary(tmp_path);
    throw InputError(path, "", std::string("cannot replace output file (") + std::strerror(err) + ")");
  }
  ForgetTemporary(tmp_path);
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& content) {
  Rename(WriteTemporary(path, content), path);
}

void WriteFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::string> temporaries;
  try {
    for (const auto& [path, content] : files) temporaries.push_back(WriteTemporary(path, content));
  } catch (...) {
    for (const std::string& tmp : temporaries) RemoveTemporary(tmp);
    throw;
  }
  for (size_t i = 0; i < files.size(); ++i) {
    try {
      Rename(temporaries[i], files[i].first);
    } catch (...) {
      for (size_t k = i + 1; k < files.size(); ++k) RemoveTemporary(temporaries[k]);
      throw;
    }
  }
}

namespace {

namespace fs = std::filesystem;

constexpr size_t kMaxLinkedEntries = 1000;

// Writes `content` into the new file `path` (fsync'ed); false on any failure.
bool WriteNewFile(const std::string& path, const std::string& content, int* error) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) {
    *error = errno;
    return false;
  }
  if (!WriteAll(fd, content)) {
    *error = errno;
    ::close(fd);
    return false;
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    *error = errno;
    return false;
  }
  return true;
}

void SyncFolder(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

// Mirrors `from` into the new folder `to` with hard links (folders recreated, symlinks
// copied), leaving out `skip` at the top level; every created path is appended to
// `created` (and registered for cleanup). False when something cannot be linked.
bool LinkTree(const fs::path& from, const fs::path& to, const std::set<std::string>& skip,
              bool top, std::vector<std::pair<std::string, int>>* created) {
  std::error_code ec;
  for (fs::directory_iterator it(from, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (top && skip.count(name)) continue;
    if (created->size() >= kMaxLinkedEntries) return false;
    const fs::path target = to / name;
    const fs::file_status st = fs::symlink_status(it->path(), ec);
    if (ec) return false;
    // Registered for the signal cleanup before it exists, so that no moment leaves an
    // entry the cleanup does not know (removing a path not yet made is harmless).
    const bool folder = fs::is_directory(st) && !fs::is_symlink(st);
    created->emplace_back(target.string(), RegisterCleanup(target.string(), folder));
    if (fs::is_symlink(st)) {
      const fs::path link = fs::read_symlink(it->path(), ec);
      if (ec || ::symlink(link.c_str(), target.c_str()) != 0) return false;
    } else if (folder) {
      if (::mkdir(target.c_str(), 0755) != 0) return false;
      if (!LinkTree(it->path(), target, skip, false, created)) return false;
    } else {
      if (::link(it->path().c_str(), target.c_str()) != 0) return false;
    }
  }
  return !ec;
}

// Makes a new folder `prefix` + 6 random characters, registered for the signal cleanup
// before it exists (mkdtemp would leave a moment between making and registering it).
// Returns its path, or "" (with `*handle` -1) when it cannot be made.
std::string MakeStagingFolder(const std::string& prefix, int* handle) {
  static const char kChars[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
  uint64_t state = static_cast<uint64_t>(::getpid()) * 0x9e3779b97f4a7c15ULL ^
                   static_cast<uint64_t>(reinterpret_cast<uintptr_t>(&prefix));
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::string name = prefix;
    for (int k = 0; k < 6; ++k) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL + static_cast<uint64_t>(attempt);
      name += kChars[(state >> 33) % (sizeof(kChars) - 1)];
    }
    *handle = RegisterCleanup(name, true);
    if (::mkdir(name.c_str(), 0700) == 0) return name;
    const int error = errno;
    UnregisterCleanup(*handle);
    *handle = -1;
    if (error != EEXIST) return "";
  }
  return "";
}

}  // namespace

bool CommitOutputSet(const std::string& dir,
                     const std::vector<std::pair<std::string, std::string>>& files,
                     const std::vector<std::string>& remove) {
  std::error_code ec;
  const fs::path folder = fs::absolute(dir, ec).lexically_normal();
  const fs::path parent = folder.parent_path();
  std::set<std::string> skip(remove.begin(), remove.end());
  for (const auto& f : files) skip.insert(f.first);
  // The staging folder beside `dir`, on the same file system unless `dir` is a mount point.
  const std::string prefix = (parent / ("." + folder.filename().string() + ".rigcal-")).string();
  std::vector<std::pair<std::string, int>> created;  // newest last
  const auto discard = [&]() {
    for (auto it = created.rbegin(); it != created.rend(); ++it) {
      fs::remove(it->first, ec);
      UnregisterCleanup(it->second);
    }
    created.clear();
  };
  bool swapped = false;
  int staging_handle = -1;
  const std::string staging = MakeStagingFolder(prefix, &staging_handle);
  if (!staging.empty()) {
    created.emplace_back(staging, staging_handle);
    struct stat st;
    if (::stat(folder.c_str(), &st) == 0) ::chmod(staging.c_str(), st.st_mode & 07777);
    bool ok = LinkTree(folder, staging, skip, true, &created);
    int error = 0;
    std::string failed;
    for (size_t i = 0; ok && i < files.size(); ++i) {
      const std::string path = (fs::path(staging) / files[i].first).string();
      created.emplace_back(path, RegisterCleanup(path));  // before it exists (see LinkTree)
      ok = WriteNewFile(path, files[i].second, &error);
      if (!ok) failed = files[i].first;  // may exist, partly written: removed by discard()
    }
    if (!ok && !failed.empty() && (error == ENOSPC || error == EDQUOT || error == EFBIG)) {
      discard();
      throw InputError((folder / failed).string(), "",
                       std::string("cannot write output file (") + std::strerror(error) +
                           "); free disk space or choose another " + OptionName("WriteFilesAtomically::dir") +
                           " folder");
    }
    if (ok) {
      // After the exchange `staging` names the old folder. The cleanup then finds there the
      // entries registered above (linked or replaced names) and these, which only the old
      // folder has: the files the new set removes.
      for (const std::string& r : remove) {
        if (fs::exists(fs::symlink_status(folder / r, ec))) {
          const std::string path = (fs::path(staging) / r).string();
          created.emplace_back(path, RegisterCleanup(path));
        }
      }
      SyncFolder(staging);
      swapped = ::renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, folder.c_str(),
                            RENAME_EXCHANGE) == 0;
    }
    if (swapped) {
      SyncFolder(parent.string());
      // `staging` now names the old folder: its registrations point at the old entries,
      // which are exactly what is to be removed.
      fs::remove_all(staging, ec);
      for (auto& c : created) UnregisterCleanup(c.second);
      created.clear();
    } else {
      discard();
    }
  }
  if (swapped) return true;
  // Each file atomically on its own, then the removals.
  std::vector<std::pair<std::string, std::string>> paths;
  for (const auto& f : files) paths.emplace_back((folder / f.first).string(), f.second);
  WriteFilesAtomically(paths);
  for (const std::string& r : remove) fs::remove(folder / r, ec);
  return false;
}

std::string ReadFileToString(const std::string& path) {
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int error = errno;
    if (error == EACCES || error == EPERM) {
      throw InputError(path, "", "cannot open file for reading: permission denied; make it "
                                 "readable (chmod a+r) or run as a user who may read it");
    }
    if (error == EISDIR || std::filesystem::is_directory(path)) {
      throw InputError(path, "", "is a folder, not a file; give the file's path");
    }
    throw InputError(path, "", std::string("cannot open file for reading") +
                                   (error != 0 ? " (" + std::string(std::strerror(error)) + ")"
                                               : std::string()) +
                                   "; check the path");
  }
  std::ostringstream out;
  out << in.rdbuf();
  if (in.bad()) throw InputError(path, "", "read error");
  return out.str();
}

}  // namespace rigcal
