// The certificate block of a `pneumo.gains/1` file (formats.md, "The certificate block"): what
// eq. 18 proves for these gains, over which domain and which fraction of which box. Gains keeps
// the block verbatim (its witnesses and details are for people and outside checkers); code reads
// it only through CertificateFromJson, which refuses a block that lacks a field formats.md fixes.
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "pneumo/model/binding.hpp"
#include "pneumo/model/box.hpp"
#include "pneumo/model/trajectory.hpp"

namespace pneumo::model {

struct BoundRange {
  double lower{};
  double upper{};
};

struct CertificateBlock {
  std::string method;
  UncertaintyBox box;
  double box_fraction{};           // rho >= 0: every entry of the box scaled by it
  nlohmann::json domain;           // {"boxes": [...]}, non-empty; synthesize::DomainFromJson reads it
  BoundRange C, K_m, K_M;          // eq. 16-17: C.upper, K_m.lower, K_M.upper are the certified ones
  double alpha_m_Km_minus_C{};     // eq. 18, must be > 0
  double twisting_margin{};        // eq. 18, must be > 0
  double u_peak_V{};               // the largest |u| the law can ask for over the domain
  bool holds{};                    // both margins > 0 and u_peak_V <= u_max_V
  std::optional<Trajectory> trajectory;  // details.trajectory: the reference the domain follows
  std::optional<Binding> binds;    // absent in files written before binding (the gate refuses)
};

// `block` is the value of /certificate in `file`. FormatError "FILE: /certificate/FIELD: what"
// for a missing field, a wrong type, a non-finite number or a negative box_fraction.
CertificateBlock CertificateFromJson(const nlohmann::json& block, const std::string& file);
// The certificate of `gains` (read from `file`), std::nullopt when it has none.
std::optional<CertificateBlock> CertificateOf(const Gains& gains, const std::string& file);

}  // namespace pneumo::model
