// The canonical bytes of a JSON value, what pneumo hashes and signs, so that an outside tool can
// recompute them from the file (README, "Binding and signing"):
//   - no whitespace; object keys sorted by their UTF-8 bytes; arrays in order;
//   - integers (a JSON number without '.', 'e' or 'E') in decimal; every other number as
//     printf's "%.17g" of its double, which round-trips every double exactly;
//   - strings as JSON strings, UTF-8 kept, only '"', '\\' and control characters escaped
//     (\b \f \n \r \t, else \u00xx); true, false, null.
// Pretty-printing, key order and 2.0e-5 against 2e-05 in a file do not change them.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace pneumo::model {

std::string CanonicalJson(const nlohmann::json& value);

}  // namespace pneumo::model
