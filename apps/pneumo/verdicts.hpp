// The two statements a gains file makes, printed side by side and never merged: where eq. 18
// *proves* convergence (the certificate) and where the spec was *shown* to hold (the validation).
#pragma once

#include "pneumo/model/gains.hpp"

namespace pneumo::apps {

void PrintProvenAndShown(const model::Gains& gains, const char* indent = "");

}  // namespace pneumo::apps
