// SHA-256 of input files for the provenance block (model's libsodium-backed hash).
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "pneumo/identify/report.hpp"
#include "pneumo/model/sha256.hpp"

namespace pneumo::identify {

std::string Sha256OfFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open for hashing");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return model::Sha256Hex(bytes.str());
}

}  // namespace pneumo::identify
