// The two statements a gains file makes, printed side by side and never merged: where eq. 18
// *proves* convergence (the certificate) and where the spec was *shown* to hold (the validation),
// each flagged STALE when it no longer binds the file's controller and model.
#pragma once

#include <string>
#include <vector>

#include "pneumo/model/gains.hpp"

namespace pneumo::apps {

// "FILE: /certificate/binds: alpha_m was edited after certification (...)", one per block that
// is present and no longer binds the gains (or never did).
std::vector<std::string> StaleBlocks(const model::Gains& gains, const std::string& file);

void PrintProvenAndShown(const model::Gains& gains, const std::string& file, const char* indent = "");

}  // namespace pneumo::apps
