// The bytes one process sends of its share of a distributed Monte Carlo (distribution.hpp): its
// runs' results at their positions, the traces it kept, or the error that stopped it. Doubles
// travel as their bits (memcpy), so the gathered results are the ones computed.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "pneumo/validate/monte_carlo.hpp"
#include "byte_codec.hpp"

namespace pneumo::validate::detail {

struct Share {
  bool ok{true};
  std::string error;     // when !ok: what the process threw
  int threads{};
  std::vector<std::size_t> positions;           // the runs it made
  std::vector<RunResult> results;               // at those positions
  std::vector<std::size_t> trace_positions;     // the traces it kept
  std::vector<CompactTrace> traces;
};

// One run's result (its metrics and end-stop flag), as EncodeShare sends each.
void PutRunResult(std::string* out, const RunResult& result);
RunResult GetRunResult(Reader* in);

std::string EncodeShare(const Share& share);
// Throws std::runtime_error on bytes that EncodeShare did not write.
Share DecodeShare(const std::string& bytes);

}  // namespace pneumo::validate::detail
