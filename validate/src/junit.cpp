#include "pneumo/validate/junit.hpp"

#include <cstdio>
#include <sstream>

#include "pneumo/model/atomic_file.hpp"
#include "pneumo/validate/metric_table.hpp"

namespace pneumo::validate {
namespace {

struct Case {
  std::string classname, name, failure, details;
};

std::string Format(const char* format, double a, double b = 0.0) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, format, a, b);
  return buffer;
}

std::string Limit(const Rule& r) {
  std::string s;
  if (r.min) s += Format(">= %.6g", *r.min);
  if (r.max) {
    if (!s.empty()) s += " and ";
    s += Format("<= %.6g", *r.max);
  }
  return s;
}

}  // namespace

std::string XmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string JUnitXml(const ValidationResult& r, const Spec& spec, const std::string& gains_path) {
  std::vector<Case> cases;
  const std::size_t runs = r.verdict.runs;
  for (const RuleOutcome& o : r.verdict.rules) {
    Case c{"pneumo.validate.spec", o.rule.name, "", ""};
    c.details = o.rule.metric + " " + Limit(o.rule) + "; worst " + Format("%.6g", o.worst_value) +
                " at sample " + std::to_string(o.worst_index);
    if (o.failures > 0)
      c.failure = std::to_string(o.failures) + " of " + std::to_string(runs) + " runs break " +
                  o.rule.metric + " " + Limit(o.rule) + " (worst " + Format("%.6g", o.worst_value) +
                  " at sample " + std::to_string(o.worst_index) + ")";
    cases.push_back(c);
  }
  {
    Case c{"pneumo.validate.verdict", "failure_probability", "", ""};
    c.details = std::to_string(r.verdict.failures) + " failing runs of " + std::to_string(runs) +
                Format("; %.0f %% upper bound %.6g", 100.0 * spec.confidence,
                       r.verdict.failure_probability_upper) +
                Format(" (limit %.6g)", spec.max_failure_probability);
    if (r.verdict.failures > spec.max_failed_runs ||
        r.verdict.failure_probability_upper > spec.max_failure_probability)
      c.failure = c.details;
    cases.push_back(c);
  }
  if (r.worst_case) {
    Case c{"pneumo.validate.verdict", "worst_case_search", "", ""};
    c.details = Format("max error %.6g m after %.0f simulations",
                       r.worst_case->result.metrics.max_error_m,
                       static_cast<double>(r.worst_case->simulations));
    if (!r.worst_case->broken_rules.empty() && spec.fail_on_counterexample) {
      c.failure = "a plant in the box breaks:";
      for (const std::string& b : r.worst_case->broken_rules) c.failure += " " + b;
      c.failure += "; " + c.details;
    }
    cases.push_back(c);
  }
  std::size_t failures = 0;
  for (const Case& c : cases) failures += c.failure.empty() ? 0 : 1;
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x << "<testsuites name=\"pneumo validate\" tests=\"" << cases.size() << "\" failures=\""
    << failures << "\" time=\"" << r.monte_carlo.wall_time_s << "\">\n";
  x << "  <testsuite name=\"" << XmlEscape("pneumo validate " + gains_path) << "\" tests=\""
    << cases.size() << "\" failures=\"" << failures << "\" errors=\"0\" time=\""
    << r.monte_carlo.wall_time_s << "\">\n";
  x << "    <properties>\n";
  const auto property = [&x](const std::string& name, const std::string& value) {
    x << "      <property name=\"" << XmlEscape(name) << "\" value=\"" << XmlEscape(value) << "\"/>\n";
  };
  property("gains", gains_path);
  property("plant", ToString(r.scenario.plant));
  property("runs", std::to_string(runs));
  property("seed", std::to_string(r.plan.options().seed));
  property("sampling", ToString(r.plan.options().method));
  property("verdict", r.verdict.pass ? "pass" : "fail");
  x << "    </properties>\n";
  for (const Case& c : cases) {
    x << "    <testcase classname=\"" << c.classname << "\" name=\"" << XmlEscape(c.name)
      << "\" time=\"0\">\n";
    if (!c.failure.empty())
      x << "      <failure message=\"" << XmlEscape(c.failure) << "\" type=\"spec\">"
        << XmlEscape(c.details) << "</failure>\n";
    x << "      <system-out>" << XmlEscape(c.details) << "</system-out>\n";
    x << "    </testcase>\n";
  }
  x << "  </testsuite>\n</testsuites>\n";
  return x.str();
}

void WriteJUnit(const std::string& path, const ValidationResult& result, const Spec& spec,
                const std::string& gains_path) {
  model::WriteFileAtomically(path, JUnitXml(result, spec, gains_path));
}

}  // namespace pneumo::validate
