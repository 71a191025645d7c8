// JUnit XML of a validation, for CI: one test case per spec rule (failing when any run breaks
// it), one for the bound on the failure probability, and one for the worst-case search when it
// ran. Properties carry the gains file, plant, runs and seed.
#pragma once

#include <string>

#include "pneumo/validate/spec.hpp"
#include "pneumo/validate/validation.hpp"

namespace pneumo::validate {

std::string JUnitXml(const ValidationResult& result, const Spec& spec, const std::string& gains_path);

// Atomic write; throws std::runtime_error naming the path.
void WriteJUnit(const std::string& path, const ValidationResult& result, const Spec& spec,
                const std::string& gains_path);

// &, <, >, " and ' as XML entities.
std::string XmlEscape(const std::string& text);

}  // namespace pneumo::validate
