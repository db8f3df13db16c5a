#include "rigcal/util/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <filesystem>
#include <sstream>
#include <vector>

#include "rigcal/util/error.h"

namespace rigcal {

namespace {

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
  auto fail = [&](const char* what) {
    const int err = errno;
    ::close(fd);
    std::remove(tmp_path.c_str());
    throw InputError(path, "", std::string(what) + " (" + std::strerror(err) +
                                   "); free disk space or choose another --out folder");
  };
  const char* data = content.data();
  size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write output file");
    }
    data += n;
    left -= static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) fail("cannot flush output file");
  // mkstemp creates 0600; results are meant to be shared like any other file.
  ::fchmod(fd, 0644);
  if (::close(fd) != 0) {
    const int err = errno;
    std::remove(tmp_path.c_str());
    throw InputError(path, "", std::string("cannot close output file (") + std::strerror(err) +
                                   "); free disk space or choose another --out folder");
  }
  return tmp_path;
}

void Rename(const std::string& tmp_path, const std::string& path) {
  if (std::rename(tmp_path.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp_path.c_str());
    throw InputError(path, "", std::string("cannot replace output file (") + std::strerror(err) + ")");
  }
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
    for (const std::string& tmp : temporaries) std::remove(tmp.c_str());
    throw;
  }
  for (size_t i = 0; i < files.size(); ++i) {
    try {
      Rename(temporaries[i], files[i].first);
    } catch (...) {
      for (size_t k = i + 1; k < files.size(); ++k) std::remove(temporaries[k].c_str());
      throw;
    }
  }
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
