#include "pneumo/validate/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "gnuplot.hpp"
#include "report_figures.hpp"
#include "pneumo/model/atomic_file.hpp"
#include "pneumo/model/certificate_block.hpp"
#include "pneumo/model/log_io.hpp"
#include "pneumo/model/model_plant.hpp"
#include "pneumo/validate/metric_table.hpp"
#include "pneumo/validate/monte_carlo.hpp"
#include "pneumo/validate/validation_json.hpp"

namespace pneumo::validate {
namespace {

namespace fs = std::filesystem;

using detail::F;

// Text for a Markdown table cell: '|' would end the cell.
std::string Cell(std::string_view text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

// The control figure's second panel: about 60 samples at 4 ms, each switch of u a visible step.
constexpr double kZoomLength_s = 0.25;

std::string Path(const std::string& dir, const std::string& name) {
  return (fs::path(dir) / name).string();
}

// The plant model of a run, for a log's metadata (the true mass).
model::Model PlantModelOf(const Scenario& scenario, const model::Perturbation& p) {
  model::Model m = model::Perturbed(scenario.gains.model, p);
  m.mechanics.mass_kg = TrueMass_kg(scenario, p);
  return m;
}

// t [s], e [mm] (true position), u [V], y_ref [mm], y measured [mm], s [m/s].
std::string TraceDat(const Trace& trace) {
  std::string out = "# t_s error_mm u_V y_ref_mm y_measured_mm s_m_s\n";
  for (std::size_t k = 0; k < trace.t_s.size(); ++k)
    out += F("%.4f %.6f %.5f %.4f %.4f %.6g\n", trace.t_s[k],
             1e3 * (trace.true_y_m[k] - trace.y_ref_m[k]), trace.u_V[k], 1e3 * trace.y_ref_m[k],
             1e3 * trace.y_m[k], trace.s[k]);
  return out;
}

// Per sample time: min, p5, p50, p95, max of e [mm] and of u [V] over the kept runs.
std::string EnvelopeDat(const std::vector<CompactTrace>& traces, double Ts) {
  std::string out = "# t_s e_min e_p5 e_p50 e_p95 e_max u_min u_p5 u_p50 u_p95 u_max (e in mm, u in V)\n";
  if (traces.empty()) return out;
  const std::size_t n = traces.front().error_m.size();
  std::vector<double> e(traces.size()), u(traces.size());
  const auto q = [](std::vector<double>& v, double p) {
    const double h = (static_cast<double>(v.size()) - 1.0) * p;
    const auto lo = static_cast<std::size_t>(std::floor(h));
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
  };
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t r = 0; r < traces.size(); ++r) {
      e[r] = 1e3 * static_cast<double>(traces[r].error_m[k]);
      u[r] = static_cast<double>(traces[r].u_V[k]);
    }
    std::sort(e.begin(), e.end());
    std::sort(u.begin(), u.end());
    out += F("%.4f %.5f %.5f %.5f %.5f %.5f %.4f %.4f %.4f %.4f %.4f\n", static_cast<double>(k) * Ts,
             e.front(), q(e, 0.05), q(e, 0.5), q(e, 0.95), e.back(), u.front(), q(u, 0.05),
             q(u, 0.5), q(u, 0.95), u.back());
  }
  return out;
}

const Rule* RuleOn(const Spec& spec, const std::string& metric) {
  for (const Rule& r : spec.rules)
    if (r.metric == metric && r.max) return &r;
  return nullptr;
}

std::string Limit(const Rule& r, const MetricInfo& info) {
  std::string s;
  std::string unit;
  if (!info.display_unit.empty()) unit.append(" ").append(info.display_unit);
  if (r.min) {
    s += F(">= %.4g", *r.min * info.display_scale);
    s += unit;
  }
  if (r.max) {
    if (!s.empty()) s += ", ";
    s += F("<= %.4g", *r.max * info.display_scale);
    s += unit;
  }
  return s;
}

std::string Shown(const MetricInfo& info, double value) {
  return F("%.4g", value * info.display_scale);
}

std::string FactorsText(const model::Perturbation& p) {
  const Factors f = ToFactors(p);
  std::string s;
  for (std::size_t d = 0; d < kFactorCount; ++d)
    s += F("%s%s %.3f", d ? ", " : "", FactorNames()[d], f[d]);
  if (p.phi_P_offset_kg_per_s != 0.0 || p.phi_N_offset_kg_per_s != 0.0)
    s += F(", phi offsets %+.3g / %+.3g g/s", 1e3 * p.phi_P_offset_kg_per_s, 1e3 * p.phi_N_offset_kg_per_s);
  return s;
}

std::string Join(const std::vector<std::string>& v, const char* sep = ", ") {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : sep) + x;
  return s.empty() ? "none" : s;
}

// Histogram of `values` (already in display units) as "centre count width" lines, 40 bins.
// When a few outliers squash the bulk (max > 10 x the 95th percentile, all values positive) the
// bins are geometric and *log_x is set, so both the bulk and the outliers stay readable.
std::string HistogramDat(const std::vector<double>& values, bool* log_x) {
  const auto [lo_it, hi_it] = std::minmax_element(values.begin(), values.end());
  const double lo = *lo_it, hi = *hi_it;
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  const double p95 = sorted[static_cast<std::size_t>(0.95 * static_cast<double>(sorted.size() - 1))];
  *log_x = lo > 0.0 && hi > 10.0 * p95;
  const int bins = 40;
  std::vector<double> edges(bins + 1);
  for (int b = 0; b <= bins; ++b) {
    const double f = static_cast<double>(b) / bins;
    edges[static_cast<std::size_t>(b)] =
        *log_x ? lo * std::pow(hi / lo, f)
               : (hi > lo ? lo + (hi - lo) * f : lo + (f - 0.5) * (std::abs(lo) * 0.02 + 1e-9));
  }
  std::vector<std::size_t> count(bins, 0);
  for (double v : values) {
    const auto it = std::upper_bound(edges.begin() + 1, edges.end() - 1, v);
    ++count[static_cast<std::size_t>(it - edges.begin() - 1)];
  }
  std::string out = "# bin_centre count bin_width\n";
  for (std::size_t b = 0; b < count.size(); ++b) {
    const double centre = *log_x ? std::sqrt(edges[b] * edges[b + 1]) : 0.5 * (edges[b] + edges[b + 1]);
    out += F("%.6g %zu %.6g\n", centre, count[b], edges[b + 1] - edges[b]);
  }
  return out;
}

}  // namespace

ReportOutcome WriteReport(const std::string& dir, const ValidationResult& r, const Spec& spec,
                          const ReportOptions& options) {
  fs::create_directories(dir);
  ReportOutcome out;
  out.markdown_path = Path(dir, "report.md");
  const Scenario& sc = r.scenario;
  const double Ts = sc.gains.controller.sample_time_s;
  const std::vector<RunRecord>& runs = r.monte_carlo.runs;

  // The curves: the nominal sample, the worst sample, and the worst case found, re-run with traces.
  Trace nominal, worst, found;
  const std::size_t worst_index = SummaryOf(r.aggregates, "max_error_m").max_index;
  ReplaySample(sc, r.plan, 0, &nominal);
  ReplaySample(sc, r.plan, worst_index, &worst);
  model::WriteFileAtomically(Path(dir, "nominal.dat"), TraceDat(nominal));
  model::WriteFileAtomically(Path(dir, "worst.dat"), TraceDat(worst));
  if (r.worst_case) {
    model::TwistingLaw law(sc.gains);
    ClosedLoopSimulator simulator(sc.trajectory, sc.metrics);
    RunPoint(sc, r.worst_case->worst, r.worst_case->sensor_seed, &simulator, &law, &found);
    model::WriteFileAtomically(Path(dir, "worst_case.dat"), TraceDat(found));
  }
  model::WriteFileAtomically(Path(dir, "envelope.dat"), EnvelopeDat(r.monte_carlo.traces, Ts));

  // Per run: index, true mass, max error [mm], RMS du [V], steady state [um], pass, vibration.
  std::string runs_dat = "# index mass_kg max_error_mm du_rms_V steady_state_um pass vibration_mm_s\n";
  std::vector<double> max_error_mm, vibration_mm_s;
  for (const RunRecord& run : runs) {
    const Metrics& m = run.result.metrics;
    runs_dat += F("%zu %.3f %.5f %.5f %.3f %d %.5f\n", run.sample.index,
                  TrueMass_kg(sc, run.sample.perturbation), 1e3 * m.max_error_m, m.du_rms_V,
                  1e6 * m.steady_state_error_m, Passes(spec, run.result) ? 1 : 0,
                  1e3 * m.vibration_rms_m_s);
    max_error_mm.push_back(1e3 * m.max_error_m);
    vibration_mm_s.push_back(1e3 * m.vibration_rms_m_s);
  }
  model::WriteFileAtomically(Path(dir, "runs.dat"), runs_dat);
  bool log_error = false, log_vibration = false;
  model::WriteFileAtomically(Path(dir, "hist_max_error.dat"), HistogramDat(max_error_mm, &log_error));
  model::WriteFileAtomically(Path(dir, "hist_chattering.dat"), HistogramDat(vibration_mm_s, &log_vibration));

  const detail::Window zoom = detail::MostSwitchingWindow(nominal.t_s, nominal.u_V, kZoomLength_s);
  detail::TimeFigureInput time;
  time.title = F("%s, %zu runs on the %s plant", options.gains_path.c_str(), runs.size(),
                 ToString(sc.plant).c_str());
  time.runs.push_back({"nominal.dat", "lw 1.5 lc rgb '#1a7f37'", "nominal (sample 0)"});
  time.runs.push_back({"worst.dat", "lw 1.2 lc rgb '#c0392b'", F("worst sample (%zu)", worst_index)});
  if (r.worst_case) time.runs.push_back({"worst_case.dat", "lw 1.2 dt 2 lc rgb '#8e44ad'", "worst case found"});
  if (!r.monte_carlo.traces.empty()) {
    time.envelope_dat = "envelope.dat";
    time.envelope_title = F("%zu runs kept", r.monte_carlo.traces.size());
  }
  time.u_max_V = sc.gains.controller.u_max_V;
  time.zoom_from_s = zoom.from_s;
  time.zoom_to_s = zoom.to_s;
  time.duration_s = sc.trajectory.duration_s();
  std::string gp = detail::ScriptPreamble() +
                   detail::TimeFigures(time, "position_vs_time", "error_vs_time", "control_vs_time");
  const auto limit_of = [&](const char* metric, double scale, const char* unit) {
    const Rule* rule = RuleOn(spec, metric);
    return rule ? std::optional<detail::LimitLine>(detail::LimitLine{*rule->max * scale, unit}) : std::nullopt;
  };
  const std::string of_runs = F("%s: %zu runs on the %s plant", options.gains_path.c_str(), runs.size(),
                                ToString(sc.plant).c_str());
  gp += detail::Figure("hist_max_error", 1000, 560,
                       detail::HistogramFigure({"hist_max_error.dat", of_runs + ", max tracking error of each run",
                                                "max |y - y_{ref}| over the run [mm]", max_error_mm,
                                                limit_of("max_error_m", 1e3, "mm"), log_error}));
  gp += detail::Figure("hist_chattering", 1000, 560,
                       detail::HistogramFigure({"hist_chattering.dat", of_runs + ", chattering of each run",
                                                "RMS of v - v_{ref} above 10 Hz [mm/s]", vibration_mm_s,
                                                limit_of("vibration_rms_m_s", 1e3, "mm/s"), log_vibration}));
  gp += detail::Figure("max_error_vs_mass", 1000, 560,
                       detail::ErrorMassFigure(of_runs + ", max tracking error against the true mass",
                                               max_error_mm, limit_of("max_error_m", 1e3, "mm"),
                                               r.verdict.failures > 0));
  const std::vector<std::string> figures = {"position_vs_time", "error_vs_time", "control_vs_time",
                                            "hist_max_error", "hist_chattering", "max_error_vs_mass"};
  const detail::PlotOutcome plot =
      detail::RunGnuplot(dir, "plots.gp", gp, detail::FigureFiles(figures), options.gnuplot);
  out.plots_ok = plot.ok;
  out.plot_message = plot.message;
  if (plot.ok)
    for (const std::string& f : figures) out.pngs.push_back(f + ".png"), out.svgs.push_back(f + ".svg");

  // The Markdown.
  const Verdict& v = r.verdict;
  std::ostringstream md;
  md << "# Validation of `" << options.gains_path << "`\n\n";
  md << "**Verdict: " << (v.pass ? "PASS" : "FAIL") << "**";
  if (!v.pass) md << " — " << Join(v.reasons, "; ");
  md << "\n\n";
  if (!plot.ok) md << "> **No plots:** " << plot.message << ". The data (`*.dat`) and the script (`plots.gp`) are in this directory.\n\n";
  md << "## Setup\n\n| | |\n|---|---|\n";
  md << "| command | `" << options.command_line << "` |\n";
  md << "| plant | " << ToString(sc.plant)
     << (sc.plant == PlantKind::kModel ? " (eq. 1-4, Coulomb stick-slip breaking loose at " +
                                             F("%.3g", model::BreakawayRatio(sc.gains.model)) + " x Coulomb, spool lag " +
                                             F("%.3g ms", 1e3 * model::ValveLag(sc.gains.model)) + ", RK4 " +
                                             F("%.3g ms", 1e3 * sc.model_max_step_s) + ")"
                                       : " (virtual rig: ISO 6358 valves with spool lag and leakage, Stribeck stick-slip, end stops)")
     << " |\n";
  md << "| gains | alpha_m " << sc.gains.controller.alpha_m << " m/s^3, alpha_M "
     << sc.gains.controller.alpha_M << " m/s^3, lambda " << sc.gains.controller.lambda_per_s
     << " 1/s, Ts " << 1e3 * Ts << " ms, u_max " << sc.gains.controller.u_max_V << " V |\n";
  // What eq. 18 proves, stated beside (never merged with) what this validation shows.
  const std::optional<model::CertificateBlock> c = model::CertificateOf(sc.gains, options.gains_path);
  md << "| certificate (eq. 18) | "
     << (!c ? std::string("none")
         : c->holds ? "convergence proven on " + F("%.3g", c->box_fraction) + " of its box"
                    : std::string("convergence not proven (eq. 18 does not hold for these gains)"))
     << " |\n";
  md << "| trajectory | " << sc.trajectory.segments().size() << " segments, "
     << F("%.4g s", sc.trajectory.duration_s()) << " |\n";
  md << "| box | " << F("mass ±%.3g %%, viscous ±%.3g %%, dry friction ±%.3g %%, phi ±%.3g %%, psi ±%.3g %%",
                        100 * sc.box.mass_rel, 100 * sc.box.viscous_rel, 100 * sc.box.dry_friction_rel,
                        100 * sc.box.phi_rel, 100 * sc.box.psi_rel)
     << (sc.box.phi_abs_kg_per_s > 0 ? F(", phi ± %.3g g/s absolute", 1e3 * sc.box.phi_abs_kg_per_s) : "")
     << " (" << options.box_source << ") |\n";
  md << "| true mass | " << F("%.4g - %.4g kg", TrueMass_kg(sc, FromUnit(sc.box, Factors{-1, 0, 0, 0, 0, 0, 0})),
                              TrueMass_kg(sc, FromUnit(sc.box, Factors{1, 0, 0, 0, 0, 0, 0})))
     << " |\n";
  md << "| sensors | noisy and quantized, seeded per sample |\n";
  md << "| runs | " << runs.size() << " = 1 nominal + " << (r.plan.options().include_corners ? kCornerCount : 0)
     << " corners + " << r.plan.options().random_runs << " " << ToString(r.plan.options().method) << " samples |\n";
  md << "| seed | " << r.plan.options().seed << " |\n";
  md << "| threads, wall time | " << r.monte_carlo.threads << ", " << F("%.2f s", r.monte_carlo.wall_time_s) << " |\n\n";

  md << "## Spec and verdict\n\n";
  if (!spec.description.empty()) md << spec.description << "\n\n";
  md << "| rule | metric | limit | p50 | p95 | p99 | max | failing runs | worst sample |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (const RuleOutcome& o : v.rules) {
    const MetricInfo info = *FindMetric(o.rule.metric);
    const MetricSummary& s = SummaryOf(r.aggregates, o.rule.metric);
    md << "| " << o.rule.name << " | `" << o.rule.metric << "` | " << Limit(o.rule, info) << " | "
       << Shown(info, s.p50) << " | " << Shown(info, s.p95) << " | " << Shown(info, s.p99) << " | "
       << Shown(info, s.max) << " | " << (o.failures ? "**" + std::to_string(o.failures) + "**" : "0")
       << " | " << o.worst_index << " |\n";
  }
  md << "\n" << v.failures << " of " << v.runs << " runs break at least one rule (at most "
     << spec.max_failed_runs << " allowed). One-sided " << F("%.0f", 100 * spec.confidence)
     << " % Clopper-Pearson upper bound on the failure probability: **"
     << F("%.4g", v.failure_probability_upper) << "** (limit " << F("%.4g", spec.max_failure_probability)
     << "). The corners and the nominal sample are not random draws, so the bound is read as if "
        "every run were one.\n\n";
  if (!v.failing_indices.empty()) {
    std::vector<std::string> idx;
    for (std::size_t i : v.failing_indices) idx.push_back(std::to_string(i));
    md << "Failing samples" << (v.failures > v.failing_indices.size() ? " (first 50)" : "") << ": "
       << Join(idx) << ".\n\n";
  }
  for (const Rule& rule : spec.rules)
    if (!rule.why.empty()) md << "- *" << rule.name << "*: " << rule.why << "\n";
  md << "\n## Every metric over the runs\n\n| metric | unit | p50 | p95 | p99 | max | at sample |\n"
        "|---|---|---|---|---|---|---|\n";
  for (const MetricInfo& info : MetricTable()) {
    const MetricSummary& s = SummaryOf(r.aggregates, std::string(info.name));
    md << "| `" << info.name << "` — " << Cell(info.description) << " | " << info.display_unit << " | "
       << Shown(info, s.p50) << " | " << Shown(info, s.p95) << " | " << Shown(info, s.p99) << " | "
       << Shown(info, s.max) << " | " << s.max_index << " |\n";
  }
  md << "\nThe sliding band of the 2-sliding metrics is |s| <= " << sc.metrics.sliding_band_m_s
     << " m/s (true state).\n\n## Worst runs (by max tracking error)\n\n"
        "| sample | kind | mass [kg] | max e [mm] | steady [um] | RMS du [V] | saturated [%] | broken rules | factors |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i : r.aggregates.worst_by_error) {
    const RunRecord& run = runs[i];
    const Metrics& m = run.result.metrics;
    md << "| " << i << " | " << ToString(run.sample.kind) << " | "
       << F("%.1f", TrueMass_kg(sc, run.sample.perturbation)) << " | " << F("%.3f", 1e3 * m.max_error_m)
       << " | " << F("%.1f", 1e6 * m.steady_state_error_m) << " | " << F("%.3f", m.du_rms_V) << " | "
       << F("%.2f", 100 * m.saturated_fraction) << " | " << Join(BrokenRules(spec, run.result)) << " | "
       << FactorsText(run.sample.perturbation) << " |\n";
  }
  md << "\nReplay one alone: `pneumo validate " << options.gains_path << " " << options.replay_hint
     << " --replay " << worst_index << " --report DIR`\n\n";
  md << "## Worst-case search\n\n";
  if (!r.worst_case) {
    md << "Not run (`--falsify BUDGET` runs it).\n\n";
  } else {
    const FalsifyResult& w = *r.worst_case;
    std::vector<std::string> starts;
    for (std::size_t i : w.start_indices) starts.push_back(std::to_string(i));
    md << w.method << ", " << w.simulations << " simulations, started from samples " << Join(starts)
       << " (best " << F("%.3f mm", 1e3 * w.start_max_error_m) << "), sensor seed " << w.sensor_seed
       << ".\n\nWorst point found: max |e| **" << F("%.3f mm", 1e3 * w.result.metrics.max_error_m)
       << "**, steady state " << F("%.1f um", 1e6 * w.result.metrics.steady_state_error_m)
       << ", RMS du " << F("%.3f V", w.result.metrics.du_rms_V) << ", true mass "
       << F("%.1f kg", TrueMass_kg(sc, w.worst)) << "; factors " << FactorsText(w.worst)
       << ". Broken rules: " << Join(w.broken_rules) << ".\n\n";
  }
  md << "## Plots\n\n";
  if (plot.ok) {
    md << "Position, tracking error and control input against time: the nominal sample, the worst sample"
       << (r.worst_case ? ", the worst case found" : "") << ", and envelopes over the first "
       << r.monte_carlo.traces.size() << " runs. The control figure's second panel zooms on the "
       << F("%.2f s", zoom.to_s - zoom.from_s) << " where the nominal u varies most. Each figure is also an SVG"
       << " (same name, `.svg`).\n\n";
    const std::vector<std::pair<const char*, const char*>> shown = {
        {"position and reference", "position_vs_time"}, {"tracking error", "error_vs_time"},
        {"control input", "control_vs_time"}, {"max error histogram", "hist_max_error"},
        {"chattering histogram", "hist_chattering"}, {"max error against mass", "max_error_vs_mass"}};
    for (const auto& [alt, name] : shown)
      md << "![" << alt << "](" << name << ".png) ([SVG](" << name << ".svg))\n\n";
  } else {
    md << "None: " << plot.message << ".\n";
  }
  model::WriteFileAtomically(out.markdown_path, md.str());
  return out;
}

ReportOutcome WriteReplay(const std::string& dir, const Scenario& scenario, const Spec& spec,
                          const RunRecord& run, const Trace& trace, const ReportOptions& options) {
  fs::create_directories(dir);
  ReportOutcome out;
  const std::string stem = F("sample_%zu", run.sample.index);
  const double Ts = scenario.gains.controller.sample_time_s;
  model::RigLog log = ToLog(trace, Ts, PlantModelOf(scenario, run.sample.perturbation));
  log.rig = "pneumo validate --replay " + std::to_string(run.sample.index) + " (" +
            ToString(scenario.plant) + " plant)";
  model::WriteLog(Path(dir, stem + ".csv"), log);
  model::WriteFileAtomically(Path(dir, stem + ".dat"), TraceDat(trace));
  const detail::Window zoom = detail::MostSwitchingWindow(trace.t_s, trace.u_V, kZoomLength_s);
  detail::TimeFigureInput time;
  time.title = F("%s, sample %zu (%s, %.1f kg, %s plant)", options.gains_path.c_str(), run.sample.index,
                 ToString(run.sample.kind).c_str(), TrueMass_kg(scenario, run.sample.perturbation),
                 ToString(scenario.plant).c_str());
  time.runs.push_back({stem + ".dat", "lw 1.5 lc rgb '#1f4e99'", F("sample %zu", run.sample.index)});
  time.u_max_V = scenario.gains.controller.u_max_V;
  time.zoom_from_s = zoom.from_s;
  time.zoom_to_s = zoom.to_s;
  time.duration_s = scenario.trajectory.duration_s();
  const std::vector<std::string> figures = {stem + "_position", stem + "_error", stem + "_control"};
  const std::string gp = detail::ScriptPreamble() + detail::TimeFigures(time, figures[0], figures[1], figures[2]);
  const detail::PlotOutcome plot =
      detail::RunGnuplot(dir, stem + ".gp", gp, detail::FigureFiles(figures), options.gnuplot);
  out.plots_ok = plot.ok;
  out.plot_message = plot.message;
  if (plot.ok)
    for (const std::string& f : figures) out.pngs.push_back(f + ".png"), out.svgs.push_back(f + ".svg");
  out.markdown_path = Path(dir, stem + ".md");
  std::ostringstream md;
  const bool pass = Passes(spec, run.result);
  md << "# Sample " << run.sample.index << " of `" << options.gains_path << "`\n\n";
  md << "**" << (pass ? "PASSES" : "FAILS") << " the spec**"
     << (pass ? "" : " — broken: " + Join(BrokenRules(spec, run.result))) << "\n\n";
  if (!plot.ok) md << "> **No plots:** " << plot.message << "\n\n";
  md << "`" << options.command_line << "`\n\n";
  md << "Kind " << ToString(run.sample.kind) << ", plant " << ToString(scenario.plant)
     << ", true mass " << F("%.2f kg", TrueMass_kg(scenario, run.sample.perturbation))
     << ", sensor seed " << run.sample.sensor_seed << "; factors " << FactorsText(run.sample.perturbation)
     << ".\n\n| metric | value | unit |\n|---|---|---|\n";
  for (const MetricInfo& info : MetricTable())
    md << "| `" << info.name << "` | " << Shown(info, info.value(run.result)) << " | "
       << info.display_unit << " |\n";
  md << "\nTime series: `" << stem << ".csv` (pneumo.log/1, what the controller measured, with y_ref)"
     << " and `" << stem << ".dat` (with the true position).\n\n";
  if (plot.ok)
    for (const std::string& f : figures) md << "![" << f << "](" << f << ".png) ([SVG](" << f << ".svg))\n\n";
  model::WriteFileAtomically(out.markdown_path, md.str());
  return out;
}

}  // namespace pneumo::validate
