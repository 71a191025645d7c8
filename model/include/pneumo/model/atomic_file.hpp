// Outputs are written to a temporary file beside the target and renamed over it, so a crash or
// a full disk never leaves half a file under the real name.
//
// Signals: every temporary file that exists is in a fixed registry (no allocation, no lock), so
// a SIGINT or SIGTERM handler installed by RemoveTemporaryFilesOnSignals() can unlink them with
// async-signal-safe calls only, then die of the signal as it would have. A killed command
// therefore leaves no `*.tmp.*` files, and its outputs as they were (the rename never ran).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace pneumo::model {

// Throws std::runtime_error naming the path when the file cannot be written. `mode` is that of
// the new file (before the umask): 0600 for a secret key, readable by its owner only.
void WriteFileAtomically(const std::string& path, const std::string& contents,
                         unsigned mode = 0666);

// Several outputs of one command, all or nothing: Commit() writes every temporary file first
// (a failure there removes them all and throws: no output changed), then renames each over its
// target. Only a failing rename, after every byte is safely on disk, can leave a part renamed.
class StagedWrites {
 public:
  void Add(std::string path, std::string contents);
  void Commit();

 private:
  std::vector<std::pair<std::string, std::string>> files_;
};

// Checks, before work whose result would be lost, that WriteFileAtomically(path) can succeed:
// the directory exists and a file can be created in it (a temporary one, removed at once), and
// `path` is not a directory. Throws std::runtime_error "cannot write 'PATH': why".
void CheckWritable(const std::string& path);

// Checks that `dir` is a directory files can be created in, or can be created (its nearest
// existing ancestor is a writable directory). Throws std::runtime_error
// "cannot write into 'DIR': why".
void CheckDirectoryWritable(const std::string& dir);

// Reads a whole file; throws std::runtime_error naming the path when it cannot be read.
std::string ReadWholeFile(const std::string& path);

// Installs SIGINT, SIGTERM and SIGHUP handlers that unlink every temporary file of
// WriteFileAtomically and CheckWritable in flight, then re-raise the signal with its default
// action (the exit status stays "killed by SIGINT"). For programs that do not handle these
// signals themselves; a program that does keeps writing to the end and leaves none anyway.
void RemoveTemporaryFilesOnSignals();

}  // namespace pneumo::model
