// Outputs are written to a temporary file beside the target and renamed over it, so a crash or
// a full disk never leaves half a file under the real name.
#pragma once

#include <string>

namespace pneumo::model {

// Throws std::runtime_error naming the path when the file cannot be written. `mode` is that of
// the new file (before the umask): 0600 for a secret key, readable by its owner only.
void WriteFileAtomically(const std::string& path, const std::string& contents,
                         unsigned mode = 0666);

// Checks, before work whose result would be lost, that WriteFileAtomically(path) can succeed:
// the directory exists and a file can be created in it (a temporary one, removed at once), and
// `path` is not a directory. Throws std::runtime_error "cannot write 'PATH': why".
void CheckWritable(const std::string& path);

// Reads a whole file; throws std::runtime_error naming the path when it cannot be read.
std::string ReadWholeFile(const std::string& path);

}  // namespace pneumo::model
