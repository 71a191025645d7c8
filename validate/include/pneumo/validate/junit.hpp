// JUnit XML of a validation, for CI: one test case per spec rule, one for the bound on the
// failure probability, and one for the worst-case search when it ran. Properties carry the gains
// file, plant, runs and seed. The file's failure count is 0 exactly when the verdict passes:
// runs that break a rule fail its case only when the verdict fails (a spec may tolerate a few
// failing runs, `max_failed_runs`; the case then says so and passes).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "pneumo/validate/spec.hpp"
#include "pneumo/validate/validation.hpp"

namespace pneumo::validate {

struct JUnitCase {
  std::string classname, name;
  std::string failure;  // empty: the case passes
  std::string details;  // system-out, and the failure's text
};

struct JUnitSuite {
  std::string name;
  double time_s{};
  std::vector<std::pair<std::string, std::string>> properties;
  std::vector<JUnitCase> cases;
};

// The suite of one validation ("pneumo validate GAINS").
JUnitSuite ValidationSuite(const ValidationResult& result, const Spec& spec, const std::string& gains_path);

// <testsuites name=NAME> around `suites`, with the failure counts summed.
std::string JUnitXml(const std::string& name, const std::vector<JUnitSuite>& suites);
std::string JUnitXml(const ValidationResult& result, const Spec& spec, const std::string& gains_path);

// Atomic write; throws std::runtime_error naming the path.
void WriteJUnit(const std::string& path, const ValidationResult& result, const Spec& spec,
                const std::string& gains_path);

// &, <, >, " and ' as XML entities.
std::string XmlEscape(const std::string& text);

}  // namespace pneumo::validate
