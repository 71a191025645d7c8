// What binds a certificate or a validation block to the gains it checked. Each block carries
//
//   "binds": { "sha256": "<64 hex>", "covers": ["controller", "model"],
//              "controller": { the controller settings the block was computed for } }
//
// `sha256` is SHA-256 of CanonicalJson({"controller": C, "model": M}) where C is the gains'
// controller object (law, alpha_m, alpha_M, lambda_per_s, sample_time_s, u_max_V) and M the
// embedded nominal model (formats.md's fields: schema, geometry, gas, flow, mechanics and the two
// pressures, not `fit` or `provenance`, which no stage reads), every number a double (README,
// "Binding and signing"). These are all the law, the certificate's bounds and the validation's
// plant read from the file, so any edit that could change what was proven or shown changes it.
// `covers` names what went into the hash, so that a later version can cover more and a reader
// refuses what it does not know. The `controller` copy is for people and for the message that
// says which setting was edited; it is not trusted (the hash is).
//
// A binding stops stale blocks (gains edited after checking) and hand-written ones; anyone can
// recompute a SHA-256, so it cannot stop a deliberate forger: that is what signing is for.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pneumo/model/gains.hpp"

namespace pneumo::model {

struct Binding {
  std::string sha256;                   // 64 lowercase hex digits
  std::vector<std::string> covers;      // {"controller", "model"}
  ControllerSettings controller;        // as recorded in the block
};

// The bytes that are hashed, and their hash, for these gains' controller and model.
std::string BoundBytes(const Gains& gains);
std::string BoundSha256(const Gains& gains);

// The "binds" object for these gains, for every writer of a certificate or validation block.
nlohmann::json BindingJson(const Gains& gains);

// Reads a "binds" object; FormatError "FILE: POINTER/field: what" when malformed or when it
// covers something else than {"controller", "model"}.
Binding BindingFromJson(const nlohmann::json& j, const std::string& file,
                        const std::string& pointer);

// Empty when `binding` binds these gains; else why not, in words, e.g. "alpha_m was edited after
// validation (the block was computed for 200, the file has 250): the validation block binds
// sha256 X, the gains hash to Y". `block` is "certificate" or "validation"; a missing binding
// (std::nullopt) is a problem too.
std::string BindingProblem(const std::optional<Binding>& binding, const Gains& gains,
                           const std::string& block);

}  // namespace pneumo::model
