#include <cmath>
#include <string>

#include "pneumo/model/errors.hpp"
#include "pneumo/synthesize/domain.hpp"

namespace pneumo::synthesize {
namespace {

struct Field {
  const char* key;
  Range DomainBox::*member;
};
constexpr Field kFields[] = {
    {"p_P_Pa", &DomainBox::p_P_Pa},           {"p_N_Pa", &DomainBox::p_N_Pa},
    {"y_m", &DomainBox::y_m},                 {"v_m_s", &DomainBox::v_m_s},
    {"ddy_ref_m_s2", &DomainBox::ddy_ref_m_s2}, {"dddy_ref_m_s3", &DomainBox::dddy_ref_m_s3},
};

[[noreturn]] void Fail(const std::string& name, const std::string& path, const std::string& what) {
  throw model::FormatError(name + ": " + path + ": " + what);
}

}  // namespace

nlohmann::json ToJson(const Domain& domain) {
  nlohmann::json boxes = nlohmann::json::array();
  for (const DomainBox& b : domain) {
    nlohmann::json j;
    for (const Field& f : kFields) j[f.key] = {(b.*f.member).lo, (b.*f.member).hi};
    boxes.push_back(j);
  }
  return {{"boxes", boxes}};
}

Domain DomainFromJson(const nlohmann::json& j, const std::string& name, const std::string& pointer) {
  if (!j.is_object() || !j.contains("boxes") || !j.at("boxes").is_array() || j.at("boxes").empty())
    Fail(name, pointer + "/boxes", "expected a non-empty array of boxes");
  Domain domain;
  const nlohmann::json& boxes = j.at("boxes");
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const std::string at = pointer + "/boxes/" + std::to_string(i);
    if (!boxes[i].is_object()) Fail(name, at, "expected an object");
    DomainBox b;
    for (const Field& f : kFields) {
      const std::string path = at + "/" + f.key;
      if (!boxes[i].contains(f.key)) Fail(name, path, "missing required [lo, hi]");
      const nlohmann::json& r = boxes[i].at(f.key);
      if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number())
        Fail(name, path, "expected [lo, hi] of two numbers");
      const double lo = r[0].get<double>(), hi = r[1].get<double>();
      if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi)
        Fail(name, path, "expected finite lo <= hi");
      b.*f.member = {lo, hi};
    }
    if (b.p_P_Pa.lo <= 0.0 || b.p_N_Pa.lo <= 0.0)
      Fail(name, at, "pressures must be positive (absolute)");
    domain.push_back(b);
  }
  return domain;
}

}  // namespace pneumo::synthesize
