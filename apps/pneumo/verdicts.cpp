#include "verdicts.hpp"

#include <cstdio>
#include <string>

#include "pneumo/model/binding.hpp"
#include "pneumo/model/certificate_block.hpp"
#include "pneumo/model/validation_block.hpp"

namespace pneumo::apps {
namespace {

std::string Proven(const std::optional<model::CertificateBlock>& c) {
  if (!c) return "no certificate in the file";
  if (!c->holds) {
    return c->box_fraction > 0.0
               ? "the certificate does not hold"
               : "nowhere: eq. 18 or |u| <= u_max fails for these gains even on the nominal model";
  }
  char text[120];
  std::snprintf(text, sizeof text, "on %.3g of the box (box_fraction), over the certificate's domain",
                c->box_fraction);
  return text;
}

std::string Shown(const std::optional<model::ValidationBlock>& v) {
  if (!v) return "not validated";
  char text[400];
  std::snprintf(text, sizeof text, "%s on the %s plant over %s: %zu of %zu runs fail, 95 %% bound %.4g",
                v->passed ? "PASS" : "FAIL", v->plant.c_str(), v->box_source.c_str(), v->failures, v->runs,
                v->failure_probability_upper);
  return text;
}

}  // namespace

std::vector<std::string> StaleBlocks(const model::Gains& gains, const std::string& file) {
  std::vector<std::string> out;
  std::string problem;
  if (const auto c = model::CertificateOf(gains, file))
    if (!(problem = model::BindingProblem(c->binds, gains, "certificate")).empty()) out.push_back(file + ": " + problem);
  if (const auto v = model::ValidationOf(gains, file))
    if (!(problem = model::BindingProblem(v->binds, gains, "validation")).empty()) out.push_back(file + ": " + problem);
  return out;
}

void PrintProvenAndShown(const model::Gains& gains, const std::string& file, const char* indent) {
  std::printf("%sproven (eq. 18, certified bounds): %s\n", indent,
              Proven(model::CertificateOf(gains, file)).c_str());
  std::printf("%sshown (Monte Carlo of the sampled plant): %s\n", indent,
              Shown(model::ValidationOf(gains, file)).c_str());
  for (const std::string& stale : StaleBlocks(gains, file))
    std::printf("%sSTALE (says nothing of these gains): %s\n", indent, stale.c_str());
}

}  // namespace pneumo::apps
