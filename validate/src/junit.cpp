#include "pneumo/validate/junit.hpp"

#include <cstdio>
#include <sstream>

#include "pneumo/model/atomic_file.hpp"
#include "pneumo/validate/metric_table.hpp"

namespace pneumo::validate {
namespace {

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

JUnitSuite ValidationSuite(const ValidationResult& r, const Spec& spec, const std::string& gains_path) {
  JUnitSuite suite{"pneumo validate " + gains_path, r.monte_carlo.wall_time_s, {}, {}};
  const std::size_t runs = r.verdict.runs;
  for (const RuleOutcome& o : r.verdict.rules) {
    JUnitCase c{"pneumo.validate.spec", o.rule.name, "", ""};
    c.details = o.rule.metric + " " + Limit(o.rule) + "; worst " + Format("%.6g", o.worst_value) +
                " at sample " + std::to_string(o.worst_index);
    if (o.failures > 0) {
      const std::string broken = std::to_string(o.failures) + " of " + std::to_string(runs) + " runs break " +
                                 o.rule.metric + " " + Limit(o.rule) + " (worst " + Format("%.6g", o.worst_value) +
                                 " at sample " + std::to_string(o.worst_index) + ")";
      if (r.verdict.pass)
        c.details = broken + ", within what the spec tolerates (max_failed_runs " +
                    std::to_string(spec.max_failed_runs) + ", the bound below)";
      else
        c.failure = broken;
    }
    suite.cases.push_back(c);
  }
  {
    JUnitCase c{"pneumo.validate.verdict", "failure_probability", "", ""};
    c.details = std::to_string(r.verdict.failures) + " failing runs of " + std::to_string(runs) +
                Format("; %.0f %% upper bound %.6g", 100.0 * spec.confidence,
                       r.verdict.failure_probability_upper) +
                Format(" (limit %.6g)", spec.max_failure_probability);
    if (r.verdict.failures > spec.max_failed_runs ||
        r.verdict.failure_probability_upper > spec.max_failure_probability)
      c.failure = c.details;
    suite.cases.push_back(c);
  }
  if (r.worst_case) {
    JUnitCase c{"pneumo.validate.verdict", "worst_case_search", "", ""};
    c.details = Format("max error %.6g m after %.0f simulations",
                       r.worst_case->result.metrics.max_error_m,
                       static_cast<double>(r.worst_case->simulations));
    if (!r.worst_case->broken_rules.empty() && spec.fail_on_counterexample) {
      c.failure = "a plant in the box breaks:";
      for (const std::string& b : r.worst_case->broken_rules) c.failure += " " + b;
      c.failure += "; " + c.details;
    }
    suite.cases.push_back(c);
  }
  suite.properties = {{"gains", gains_path},
                      {"plant", ToString(r.scenario.plant)},
                      {"runs", std::to_string(runs)},
                      {"seed", std::to_string(r.plan.options().seed)},
                      {"sampling", ToString(r.plan.options().method)},
                      {"verdict", r.verdict.pass ? "pass" : "fail"}};
  return suite;
}

std::string JUnitXml(const std::string& name, const std::vector<JUnitSuite>& suites) {
  const auto failures_of = [](const JUnitSuite& s) {
    std::size_t n = 0;
    for (const JUnitCase& c : s.cases) n += c.failure.empty() ? 0 : 1;
    return n;
  };
  std::size_t tests = 0, failures = 0;
  double time_s = 0.0;
  for (const JUnitSuite& s : suites) tests += s.cases.size(), failures += failures_of(s), time_s += s.time_s;
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x << "<testsuites name=\"" << XmlEscape(name) << "\" tests=\"" << tests << "\" failures=\"" << failures
    << "\" time=\"" << time_s << "\">\n";
  for (const JUnitSuite& s : suites) {
    x << "  <testsuite name=\"" << XmlEscape(s.name) << "\" tests=\"" << s.cases.size() << "\" failures=\""
      << failures_of(s) << "\" errors=\"0\" time=\"" << s.time_s << "\">\n";
    x << "    <properties>\n";
    for (const auto& [key, value] : s.properties)
      x << "      <property name=\"" << XmlEscape(key) << "\" value=\"" << XmlEscape(value) << "\"/>\n";
    x << "    </properties>\n";
    for (const JUnitCase& c : s.cases) {
      x << "    <testcase classname=\"" << XmlEscape(c.classname) << "\" name=\"" << XmlEscape(c.name)
        << "\" time=\"0\">\n";
      if (!c.failure.empty())
        x << "      <failure message=\"" << XmlEscape(c.failure) << "\" type=\"spec\">"
          << XmlEscape(c.details) << "</failure>\n";
      x << "      <system-out>" << XmlEscape(c.details) << "</system-out>\n";
      x << "    </testcase>\n";
    }
    x << "  </testsuite>\n";
  }
  x << "</testsuites>\n";
  return x.str();
}

std::string JUnitXml(const ValidationResult& r, const Spec& spec, const std::string& gains_path) {
  return JUnitXml("pneumo validate", {ValidationSuite(r, spec, gains_path)});
}

void WriteJUnit(const std::string& path, const ValidationResult& result, const Spec& spec,
                const std::string& gains_path) {
  model::WriteFileAtomically(path, JUnitXml(result, spec, gains_path));
}

}  // namespace pneumo::validate
