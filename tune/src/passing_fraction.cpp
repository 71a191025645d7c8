#include <algorithm>

#include "pneumo/synthesize/synthesize.hpp"
#include "pneumo/tune/tune.hpp"

namespace pneumo::tune {

PassingFraction LargestPassingFraction(const validate::Scenario& scenario,
                                       const validate::Spec& spec,
                                       const validate::ValidationOptions& options,
                                       double tolerance) {
  PassingFraction out;
  const auto passes = [&](double fraction) {
    validate::Scenario s = scenario;
    s.box = validate::ScaledBox(scenario.box, fraction);
    ++out.validations;
    return validate::Validate(s, spec, options).verdict.pass;
  };
  out.box_fraction = std::max(0.0, synthesize::LargestFeasibleFraction(passes, tolerance));
  return out;
}

}  // namespace pneumo::tune
