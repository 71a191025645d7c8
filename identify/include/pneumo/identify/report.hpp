// Outputs of `pneumo identify` besides the model: SHA-256 for provenance, the report as JSON,
// gnuplot plots.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "pneumo/identify/identify.hpp"

namespace pneumo::identify {

// SHA-256 (FIPS 180-4, model/sha256.hpp) of a file's bytes, as 64 lowercase hex digits; throws
// std::runtime_error naming the file when it cannot be read.
std::string Sha256OfFile(const std::string& path);

// The whole result as one JSON object (status, message, fit block, box).
nlohmann::json ResultToJson(const IdentifyResult& result);

// Writes figures into `directory` (created if needed) with gnuplot, each as NAME.png and
// NAME.svg with its script NAME.gp and data: for each fitted log (logK_*) and each held-out log
// (heldoutK_*), measured vs model pressures over the whole log and zoomed on its liveliest 1.5 s,
// and their residuals; the flow characteristic of each chamber with the bench's points (flow_P,
// flow_N). Returns the written figure files. Throws std::runtime_error when the directory cannot
// be written or gnuplot fails (the message says which).
std::vector<std::string> WritePlots(const IdentifyResult& result,
                                    const std::vector<NamedLog>& logs,
                                    const std::vector<NamedFlow>& flows,
                                    const IdentifyOptions& options, const std::string& directory,
                                    const std::vector<NamedLog>& validation_logs = {});

}  // namespace pneumo::identify
