#include "pneumo/model/certificate_block.hpp"

#include "json_fields.hpp"
#include "pneumo/model/json_io.hpp"

namespace pneumo::model {
namespace {

BoundRange RangeFromJson(const detail::JsonObject& o) { return {o.Number("lower"), o.Number("upper")}; }

}  // namespace

CertificateBlock CertificateFromJson(const nlohmann::json& block, const std::string& file) {
  const detail::JsonObject o(block, file, "/certificate");
  CertificateBlock c;
  c.method = o.String("method");
  c.box = BoxFromJson(o.Object("box").value(), file, o.Path("box"));
  // No default: formats.md fixes the field, and "absent" has meant 1 to one reader, 0 to another.
  c.box_fraction = o.NonNegative("box_fraction");
  const detail::JsonObject domain = o.Object("domain");
  (void)domain.Array("boxes");
  c.domain = domain.value();
  c.C = RangeFromJson(o.Object("C"));
  c.K_m = RangeFromJson(o.Object("K_m"));
  c.K_M = RangeFromJson(o.Object("K_M"));
  const detail::JsonObject conditions = o.Object("conditions");
  c.alpha_m_Km_minus_C = conditions.Number("alpha_m_Km_minus_C");
  c.twisting_margin = conditions.Number("twisting_margin");
  c.u_peak_V = conditions.Number("u_peak_V");
  c.holds = o.Bool("holds");
  if (o.Has("details")) {
    const detail::JsonObject details = o.Object("details");
    if (details.Has("trajectory"))
      c.trajectory = TrajectoryFromJson(details.Object("trajectory").value(),
                                        file + ": " + details.Path("trajectory"));
  }
  if (o.Has("binds")) c.binds = BindingFromJson(o.Object("binds").value(), file, o.Path("binds"));
  return c;
}

std::optional<CertificateBlock> CertificateOf(const Gains& gains, const std::string& file) {
  if (gains.certificate.is_null()) return std::nullopt;
  return CertificateFromJson(gains.certificate, file);
}

}  // namespace pneumo::model
