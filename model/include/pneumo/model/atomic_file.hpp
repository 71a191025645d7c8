// Outputs are written to a temporary file beside the target and renamed over it, so a crash or
// a full disk never leaves half a file under the real name.
#pragma once

#include <string>

namespace pneumo::model {

// Throws std::runtime_error naming the path when the file cannot be written.
void WriteFileAtomically(const std::string& path, const std::string& contents);

// Reads a whole file; throws std::runtime_error naming the path when it cannot be read.
std::string ReadWholeFile(const std::string& path);

}  // namespace pneumo::model
