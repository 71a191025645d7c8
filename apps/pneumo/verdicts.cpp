#include "verdicts.hpp"

#include <cstdio>
#include <string>

namespace pneumo::apps {
namespace {

std::string Proven(const nlohmann::json& c) {
  if (!c.is_object()) return "no certificate in the file";
  if (!c.value("holds", false)) {
    const double f = c.value("box_fraction", 1.0);
    return f > 0.0 ? "the certificate does not hold" : "nowhere: eq. 18 or |u| <= u_max fails for these gains even on the nominal model";
  }
  char text[120];
  std::snprintf(text, sizeof text, "on %.3g of the box (box_fraction), over the certificate's domain",
                c.value("box_fraction", 1.0));  // formats.md: absent means the whole box
  return text;
}

std::string Shown(const nlohmann::json& v) {
  if (!v.is_object() || !v.contains("verdict")) return "not validated";
  const nlohmann::json& verdict = v.at("verdict");
  char text[400];
  std::snprintf(text, sizeof text, "%s on the %s plant over %s: %zu of %zu runs fail, 95 %% bound %.4g",
                verdict.value("pass", false) ? "PASS" : "FAIL", v.value("plant", std::string("?")).c_str(),
                v.value("box_source", std::string("?")).c_str(), verdict.value("failures", std::size_t{0}),
                v.value("runs", std::size_t{0}), verdict.value("failure_probability_upper", 1.0));
  return text;
}

}  // namespace

void PrintProvenAndShown(const model::Gains& gains, const char* indent) {
  std::printf("%sproven (eq. 18, certified bounds): %s\n", indent, Proven(gains.certificate).c_str());
  std::printf("%sshown (Monte Carlo of the sampled plant): %s\n", indent, Shown(gains.validation).c_str());
}

}  // namespace pneumo::apps
