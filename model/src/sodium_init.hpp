// Private: libsodium must be initialized once before use (it picks implementations and seeds its
// random generator); sodium_init is thread-safe and cheap after the first call.
#pragma once

#include <sodium.h>

#include "pneumo/model/errors.hpp"

namespace pneumo::model::detail {

inline void InitSodium() { PNEUMO_CHECK(sodium_init() >= 0); }

}  // namespace pneumo::model::detail
