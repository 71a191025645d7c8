#include "pneumo/model/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

namespace pneumo::model {
namespace {

std::string ErrnoText() { return std::strerror(errno); }

// The registry of temporary files in flight. A slot is free (0), being filled (1) or holds a
// path (2); the signal handler reads only slots in state 2, whose bytes are complete (release
// store after the copy, acquire load in the handler). Fixed storage: nothing to allocate or
// lock in a handler. 64 slots cover every output a command writes at once (StagedWrites of a
// few files, the report's dozen written one after another, threads of a validation none); a
// path that finds no slot or is too long is written anyway, unregistered.
constexpr int kSlots = 64;
constexpr std::size_t kMaxPath = 4096;
struct Slot {
  std::atomic<int> state{0};
  char path[kMaxPath];
};
Slot g_slots[kSlots];

// Registers `path`; returns the slot index or -1.
int Register(const std::string& path) {
  if (path.size() + 1 > kMaxPath) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (!g_slots[i].state.compare_exchange_strong(expected, 1, std::memory_order_acquire)) continue;
    std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
    g_slots[i].state.store(2, std::memory_order_release);
    return i;
  }
  return -1;
}

void Unregister(int slot) {
  if (slot >= 0) g_slots[slot].state.store(0, std::memory_order_release);
}

// A temporary file: registered before it is created, unlinked and unregistered unless it was
// renamed (Release()).
class Temporary {
 public:
  explicit Temporary(std::string path) : path_(std::move(path)), slot_(Register(path_)) {}
  ~Temporary() {
    if (created_ && !released_) ::unlink(path_.c_str());
    Unregister(slot_);
  }
  Temporary(const Temporary&) = delete;
  Temporary& operator=(const Temporary&) = delete;
  const std::string& path() const { return path_; }
  void Release() { released_ = true; }
  void Created() { created_ = true; }

 private:
  std::string path_;
  int slot_;
  bool created_{false};
  bool released_{false};
};

extern "C" void RemoveTemporariesAndDie(int signal_number) {
  // Async-signal-safe: atomic loads, unlink, signal, raise.
  for (Slot& slot : g_slots)
    if (slot.state.load(std::memory_order_acquire) == 2) ::unlink(slot.path);
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

// Tests only: PNEUMO_TEST_WRITE_PAUSE_MS holds every atomic write this long between writing its
// temporary file and renaming it, so that a test can send a signal while one is in flight.
void PauseForTests() {
  static const long pause_ms = [] {
    const char* text = std::getenv("PNEUMO_TEST_WRITE_PAUSE_MS");
    return text == nullptr ? 0L : std::strtol(text, nullptr, 10);
  }();
  if (pause_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(pause_ms));
}

// Writes `contents` to the temporary file (created exclusively), fsynced and closed.
void WriteTemporary(const std::string& path, Temporary* tmp, const std::string& contents,
                    unsigned mode = 0666) {
  // O_EXCL: never write through a stale file or a symlink someone left under the temporary name.
  const int fd = ::open(tmp->path().c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC,
                        static_cast<mode_t>(mode));
  if (fd < 0) throw std::runtime_error("cannot write '" + path + "': " + ErrnoText());
  tmp->Created();
  const auto fail = [&](const std::string& what) {
    const std::string reason = ErrnoText();
    ::close(fd);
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
    throw std::runtime_error("cannot write '" + path + "': close failed: " + ErrnoText());
  }
}

void RenameOver(const std::string& path, Temporary* tmp) {
  PauseForTests();
  if (std::rename(tmp->path().c_str(), path.c_str()) != 0) {
    throw std::runtime_error("cannot write '" + path + "': rename failed: " + ErrnoText());
  }
  tmp->Release();
}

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
  Temporary tmp(TemporaryPathFor(path));
  const int fd = ::open(tmp.path().c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) fail(ErrnoText());
  tmp.Created();
  ::close(fd);
}

void CheckDirectoryWritable(const std::string& dir) {
  namespace fs = std::filesystem;
  const auto fail = [&](const std::string& why) {
    throw std::runtime_error("cannot write into '" + dir + "': " + why);
  };
  if (dir.empty()) fail("empty path");
  std::error_code ec;
  fs::path existing = fs::path(dir);
  // The nearest ancestor that exists (create_directories makes the rest).
  while (!fs::exists(existing, ec)) {
    if (!existing.has_parent_path() || existing.parent_path() == existing) {
      existing = ".";
      break;
    }
    existing = existing.parent_path();
    if (existing.empty()) existing = ".";
  }
  // Appended piece by piece (GCC 12 warns falsely, -Wrestrict, on "literal" + std::string).
  std::string quoted = "'";
  quoted += existing.string();
  quoted += "'";
  if (!fs::is_directory(existing, ec)) {
    quoted += existing == fs::path(dir) ? " exists and" : "";
    quoted += " is not a directory";
    fail(quoted);
  }
  if (::access(existing.c_str(), W_OK | X_OK) != 0) {
    quoted += ": ";
    quoted += ErrnoText();
    fail(quoted);
  }
}

void WriteFileAtomically(const std::string& path, const std::string& contents, unsigned mode) {
  Temporary tmp(TemporaryPathFor(path));
  WriteTemporary(path, &tmp, contents, mode);
  RenameOver(path, &tmp);
}

void StagedWrites::Add(std::string path, std::string contents) {
  files_.emplace_back(std::move(path), std::move(contents));
}

void StagedWrites::Commit() {
  std::vector<std::unique_ptr<Temporary>> temporaries;
  for (const auto& [path, contents] : files_) {
    temporaries.push_back(std::make_unique<Temporary>(TemporaryPathFor(path)));
    WriteTemporary(path, temporaries.back().get(), contents);  // a throw unlinks them all
  }
  for (std::size_t i = 0; i < files_.size(); ++i) RenameOver(files_[i].first, temporaries[i].get());
  files_.clear();
}

void RemoveTemporaryFilesOnSignals() {
  struct sigaction action {};
  action.sa_handler = RemoveTemporariesAndDie;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  for (const int signal_number : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(signal_number, &action, nullptr);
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
