// Well-formed certificate and validation blocks for test gains, bound to them (binds.sha256 of
// their controller and model), as synthesize and validate write them, with only the fields the
// readers require.
#pragma once

#include <nlohmann/json.hpp>

#include "pneumo/model/binding.hpp"
#include "pneumo/model/gains.hpp"
#include "pneumo/model/json_io.hpp"

namespace pneumo::test {

inline nlohmann::json CertificateFor(const model::Gains& g, bool holds = true) {
  return {{"method", "test"},
          {"box", model::ToJson(model::UncertaintyBox{})},
          {"box_fraction", 1.0},
          {"domain",
           {{"boxes",
             {{{"p_P_Pa", {1e5, 7e5}}, {"p_N_Pa", {1e5, 7e5}}, {"y_m", {-0.2, 0.2}}, {"v_m_s", {-1.0, 1.0}},
               {"ddy_ref_m_s2", {-2.4, 2.4}}, {"dddy_ref_m_s3", {-32.0, 32.0}}}}}}},
          {"C", {{"upper", 10.0}, {"lower", 8.0}}},
          {"K_m", {{"lower", 0.5}, {"upper", 0.6}}},
          {"K_M", {{"upper", 1.5}, {"lower", 1.4}}},
          {"conditions", {{"alpha_m_Km_minus_C", 1.0}, {"twisting_margin", 2.0}, {"u_peak_V", 9.0}}},
          {"holds", holds},
          {"binds", model::BindingJson(g)}};
}

inline nlohmann::json ValidationFor(const model::Gains& g, bool passed = true) {
  return {{"passed", passed},
          {"plant", "model"},
          {"runs", 10},
          {"seed", 1},
          {"sampling", {{"method", "lhs"}, {"random_runs", 9}}},
          {"box", model::ToJson(model::UncertaintyBox{})},
          {"box_source", "test"},
          {"verdict", {{"pass", passed}, {"failures", passed ? 0 : 3}, {"failure_probability_upper", 0.26}}},
          {"binds", model::BindingJson(g)}};
}

// `g` with both blocks, bound to it as it is now.
inline model::Gains WithBoundBlocks(model::Gains g) {
  g.certificate = CertificateFor(g);
  g.validation = ValidationFor(g);
  return g;
}

}  // namespace pneumo::test
