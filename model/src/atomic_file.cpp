#include "pneumo/model/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace pneumo::model {
namespace {

std::string ErrnoText() { return std::strerror(errno); }

// Unique within the machine: the pid separates processes, the counter threads and calls.
std::string TemporaryPathFor(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

}  // namespace

void CheckWritable(const std::string& path) {
  const auto fail = [&](const std::string& why) {
    throw std::runtime_error("cannot write '" + path + "': " + why);
  };
  if (path.empty()) fail("empty path");
  const auto slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0) fail("directory '" + dir + "': " + ErrnoText());
  if (!S_ISDIR(st.st_mode)) fail("'" + dir + "' is not a directory");
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) fail("it is a directory");
  // What the real write does first: create the temporary file beside the target.
  const std::string tmp = TemporaryPathFor(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) fail(ErrnoText());
  ::close(fd);
  ::unlink(tmp.c_str());
}

void WriteFileAtomically(const std::string& path, const std::string& contents, unsigned mode) {
  const std::string tmp = TemporaryPathFor(path);
  // O_EXCL: never write through a stale file or a symlink someone left under the temporary name.
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, static_cast<mode_t>(mode));
  if (fd < 0) throw std::runtime_error("cannot write '" + path + "': " + ErrnoText());

  const auto fail = [&](const std::string& what) {
    const std::string reason = ErrnoText();
    ::close(fd);
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write '" + path + "': " + what + ": " + reason);
  };
  const char* data = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write failed");
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  // Without fsync a crash right after the rename could leave an empty file under the real name.
  if (::fsync(fd) != 0) fail("fsync failed");
  if (::close(fd) != 0) {
    const std::string reason = ErrnoText();
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write '" + path + "': close failed: " + reason);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = ErrnoText();
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write '" + path + "': rename failed: " + reason);
  }
}

std::string ReadWholeFile(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw std::runtime_error("cannot read '" + path + "': " + ErrnoText());
  std::string out;
  char buffer[1 << 16];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) out.append(buffer, n);
  const bool failed = std::ferror(f) != 0;
  const std::string reason = failed ? ErrnoText() : std::string();
  std::fclose(f);
  if (failed) throw std::runtime_error("cannot read '" + path + "': " + reason);
  return out;
}

}  // namespace pneumo::model
