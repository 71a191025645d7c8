// Coverage of each chamber's (u, p) plane by the logs and the bench, weighted by the operating
// trajectory; the box widening and the suggested experiment where it is missing.
#include "coverage.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

#include "pneumo/model/law.hpp"
#include "pneumo/model/model_plant.hpp"
#include "uncertainty.hpp"

namespace pneumo::identify {

std::string InputBinText(InputBin bin, double u_max_V) {
  char b[64];
  const double n = 0.05 * u_max_V, l = 0.2 * u_max_V;
  switch (bin) {
    case InputBin::kNegativeLarge: std::snprintf(b, sizeof b, "u <= -%.3g V", l); break;
    case InputBin::kNegative: std::snprintf(b, sizeof b, "-%.3g < u <= -%.3g V", l, n); break;
    case InputBin::kNearNull: std::snprintf(b, sizeof b, "|u| < %.3g V", n); break;
    case InputBin::kPositive: std::snprintf(b, sizeof b, "%.3g <= u < %.3g V", n, l); break;
    case InputBin::kPositiveLarge: std::snprintf(b, sizeof b, "u >= %.3g V", l); break;
  }
  return b;
}

namespace detail {
namespace {

constexpr double kBar = 1e5;

InputBin BinOf(double u, double u_max) {
  const double n = 0.05 * u_max, l = 0.2 * u_max;
  if (u <= -l) return InputBin::kNegativeLarge;
  if (u <= -n) return InputBin::kNegative;
  if (u < n) return InputBin::kNearNull;
  if (u < l) return InputBin::kPositive;
  return InputBin::kPositiveLarge;
}

std::string Share(double x) {
  char b[32];
  std::snprintf(b, sizeof b, x > 0.0 && x < 0.01 ? "%.1f %%" : "%.0f %%", 100.0 * x);
  return b;
}

std::string Number(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}

// Counts per chamber, input class and 1-bar pressure band.
struct Grid {
  int bar_low{}, bands{};
  std::vector<double> count[2];
  double total[2]{};
  std::size_t Index(InputBin bin, double p_Pa) const {
    const int band = std::clamp(static_cast<int>(std::floor(p_Pa / kBar)) - bar_low, 0, bands - 1);
    return static_cast<std::size_t>(static_cast<int>(bin) * bands + band);
  }
  void Add(int c, double u, double p, double u_max) {
    count[c][Index(BinOf(u, u_max), p)] += 1.0;
    total[c] += 1.0;
  }
  // The data's side: a sample also counts for the band within half a bar of it. The flows are
  // smooth in p, and where the closed loop rests is only as exact as the model (tenths of bar).
  void AddNear(int c, double u, double p, double u_max) {
    const InputBin bin = BinOf(u, u_max);
    const std::size_t i = Index(bin, p);
    count[c][i] += 1.0;
    const double other = p + (p / kBar - std::floor(p / kBar) < 0.5 ? -0.5 : 0.5) * kBar;
    if (const std::size_t j = Index(bin, other); j != i) count[c][j] += 1.0;
    total[c] += 1.0;
  }
  double Share(int c, std::size_t i) const { return total[c] > 0.0 ? count[c][i] / total[c] : 0.0; }
};

}  // namespace

std::vector<OperatingPoint> OperatingPoints(const model::Model& m,
                                            const model::Trajectory& trajectory,
                                            const model::ControllerSettings& controller) {
  model::Gains gains;
  gains.controller = controller;
  gains.model = m;
  model::TwistingLaw law(gains);
  model::ModelPlantOptions po;
  po.sample_time_s = controller.sample_time_s;
  po.sensors.ideal = true;
  po.sensors.position_span_m = m.geometry.stroke_m;
  model::ModelPlant plant(m, po);
  plant.Reset(trajectory.initial_position_m());
  law.Reset();
  const double Ts = controller.sample_time_s;
  // RestState's balanced pressures are not where the machine rests: the loop first holds the
  // start for kSettle_s, unrecorded, so the chambers reach the valve's null balance.
  constexpr double kSettle_s = 3.0;
  const model::ReferencePoint start = trajectory.At(0.0);
  for (std::size_t k = 0; k < static_cast<std::size_t>(std::llround(kSettle_s / Ts)); ++k)
    plant.Advance(law.Step(plant.Measure(), start).u_V, Ts);
  const auto n = static_cast<std::size_t>(std::llround(trajectory.duration_s() / Ts));
  std::vector<OperatingPoint> out;
  out.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const model::LawOutput u = law.Step(plant.Measure(), trajectory.At(static_cast<double>(k) * Ts));
    const model::State x = plant.true_state();
    out.push_back({u.u_V, x.p_P_Pa, x.p_N_Pa});
    plant.Advance(u.u_V, Ts);
  }
  return out;
}

Coverage AssessCoverage(const model::Model& m, const std::vector<OperatingPoint>& operating,
                        const std::vector<PreparedLog>& logs, const std::vector<BenchData>& bench,
                        const CoverageOptions& options, const std::string& operating_text) {
  Coverage cov;
  cov.assessed = true;
  cov.operating = operating_text;
  const double u_max = options.controller.u_max_V;
  cov.u_max_V = u_max;
  cov.rule = "per chamber, the share of samples in each region of u (the controller's input; a "
             "chamber N bench point at its valve's input w counts at u = -w) by 1 bar of "
             "absolute chamber pressure: operating (the closed loop), logs (the fitting logs), "
             "bench, a log sample or bench point counting also for the band within 0.5 bar of "
             "it; a region is uncovered when its operating share is at least " +
             Share(options.decisive_share) + " and the logs give it fewer than " +
             std::to_string(options.min_log_samples) + " samples or less than " +
             Number(options.covered_ratio) + " x its operating share, and the bench fewer than " +
             std::to_string(options.min_bench_points) + " points";
  Grid op, lg, bn;
  for (Grid* g : {&op, &lg, &bn}) {
    g->bar_low = static_cast<int>(std::floor(m.exhaust_pressure_Pa / kBar));
    g->bands = std::max(1, static_cast<int>(std::ceil(m.supply_pressure_Pa / kBar)) - g->bar_low);
    for (auto& c : g->count) c.assign(static_cast<std::size_t>(kInputBins * g->bands), 0.0);
  }
  for (const OperatingPoint& o : operating) op.Add(0, o.u_V, o.p_P_Pa, u_max), op.Add(1, o.u_V, o.p_N_Pa, u_max);
  std::vector<std::pair<double, double>> log_points[2], bench_points[2];  // (u, p)
  for (const PreparedLog& l : logs)
    for (std::size_t i = 0; i < l.n; ++i) {
      log_points[0].emplace_back(l.log->u_V[i], l.log->p_P_Pa[i]);
      log_points[1].emplace_back(l.log->u_V[i], l.log->p_N_Pa[i]);
    }
  for (const BenchData& b : bench)  // w is the valve's own input: u = -w for N
    for (std::size_t i = 0; i < b.w_V.size(); ++i)
      bench_points[b.chamber].emplace_back(b.chamber == 0 ? b.w_V[i] : -b.w_V[i], b.p_Pa[i]);
  for (int c = 0; c < 2; ++c) {
    for (const auto& [u, p] : log_points[c]) lg.AddNear(c, u, p, u_max);
    for (const auto& [u, p] : bench_points[c]) bn.AddNear(c, u, p, u_max);
  }
  cov.operating_samples = operating.size();
  cov.log_samples = static_cast<std::size_t>(lg.total[0]);

  for (int c = 0; c < 2; ++c)
    for (int ib = 0; ib < kInputBins; ++ib) {
      const auto bin = static_cast<InputBin>(ib);
      for (int band = 0; band < op.bands; ++band) {
        const std::size_t i = static_cast<std::size_t>(ib * op.bands + band);
        CoverageRegion r;
        r.chamber = c, r.input = bin;
        r.p_low_Pa = (op.bar_low + band) * kBar, r.p_high_Pa = r.p_low_Pa + kBar;
        r.operating_share = op.Share(c, i);
        r.log_share = lg.Share(c, i);
        r.log_samples = static_cast<std::size_t>(lg.count[c][i]);
        r.bench_share = bn.Share(c, i);
        r.bench_points = static_cast<std::size_t>(bn.count[c][i]);
        if (r.operating_share == 0.0 && r.log_samples == 0 && r.bench_points == 0) continue;
        const bool logs_cover = r.log_samples >= options.min_log_samples &&
                                r.log_share >= options.covered_ratio * r.operating_share;
        r.uncovered = r.operating_share >= options.decisive_share && !logs_cover &&
                      r.bench_points < options.min_bench_points;
        cov.regions.push_back(r);
      }
    }
  // Adjacent uncovered bands of one chamber and input class read as one finding.
  for (std::size_t k = 0; k < cov.regions.size(); ++k) {
    const CoverageRegion& r = cov.regions[k];
    if (!r.uncovered) continue;
    const bool extends = !cov.uncovered.empty() && cov.uncovered.back().chamber == r.chamber &&
                         cov.uncovered.back().input == r.input &&
                         cov.uncovered.back().p_high_Pa == r.p_low_Pa && k > 0 &&
                         cov.regions[k - 1].uncovered;
    if (!extends) cov.uncovered.push_back({r.chamber, r.input, r.p_low_Pa, r.p_low_Pa, 0, 0, 0, ""});
    CoverageFinding& f = cov.uncovered.back();
    f.p_high_Pa = r.p_high_Pa;
    f.operating_share += r.operating_share;
    (r.input == InputBin::kNearNull ? cov.uncovered_near_null : cov.uncovered_flow)[r.chamber] = true;
  }
  // A merged finding's data shares, counted afresh (a sample near two bands counts once).
  auto share_near = [&](const CoverageFinding& f, const std::vector<std::pair<double, double>>& up) {
    double in = 0.0;
    for (const auto& [u, p] : up)
      in += BinOf(u, u_max) == f.input && p >= f.p_low_Pa - 0.5 * kBar &&
            p < f.p_high_Pa + 0.5 * kBar;
    return up.empty() ? 0.0 : in / static_cast<double>(up.size());
  };
  bool near_null = false, mid = false, large = false;
  for (CoverageFinding& f : cov.uncovered) {
    f.log_share = share_near(f, log_points[f.chamber]);
    f.bench_share = share_near(f, bench_points[f.chamber]);
    const bool benched = bn.total[f.chamber] > 0.0;
    f.text = std::string("chamber ") + (f.chamber == 0 ? "P" : "N") + ", " +
             InputBinText(f.input, u_max) + ", " + Number(f.p_low_Pa / kBar) + "-" +
             Number(f.p_high_Pa / kBar) + " bar: " + Share(f.log_share) +
             " of samples (operating trajectory: " + Share(f.operating_share) +
             (benched ? ", bench: " + Share(f.bench_share) : std::string()) + ")";
    near_null |= f.input == InputBin::kNearNull;
    mid |= f.input == InputBin::kNegative || f.input == InputBin::kPositive;
    large |= f.input == InputBin::kNegativeLarge || f.input == InputBin::kPositiveLarge;
  }
  // The suggestion: an experiment of `pneumo-rig record` that dwells where the logs do not.
  const double mass = logs.empty() ? m.mechanics.mass_kg : logs.front().mass_prior_kg;
  std::vector<std::string> commands, notes;
  if (near_null) {
    const double dither = 0.6 * 0.05 * u_max;
    commands.push_back("pneumo-rig record --experiment holds --dither-V " + Number(dither) +
                       " --hold-ms 40 --duration 60 --mass " + Number(mass) + " -o holds.csv");
    notes.push_back("near null: the P controller with a random-level dither uniform in +-" +
                    Number(dither) + " V held 40 ms and reference holds of 1-3 s, where u stays "
                    "within about the dither");
  }
  if (mid || large) {
    const double amplitude = large ? 0.3 * u_max : 0.125 * u_max;
    commands.push_back("pneumo-rig record --experiment tracking --prbs-amplitude " +
                       Number(amplitude) + " --duration 60 --mass " + Number(mass) +
                       " -o tracking_prbs.csv");
    notes.push_back("|u| >= " + Number(0.05 * u_max) + " V: the tracking loop with a PRBS of +-" +
                    Number(amplitude) + " V");
  }
  for (std::size_t i = 0; i < commands.size(); ++i) {
    cov.suggestion += (i ? "; " : "") + commands[i];
    cov.suggestion_note += (i ? "; " : "") + notes[i];
  }
  if (!commands.empty())
    cov.suggestion_note += " (on a real bench the same loop; on the virtual rig add --rig R.json "
                           "for its parameters); then identify again with that log added";
  return cov;
}

model::UncertaintyBox WidenForCoverage(const model::UncertaintyBox& box, const model::Model& m,
                                       bool phi_absolute, Coverage* coverage,
                                       const CoverageOptions& options) {
  model::UncertaintyBox out = box;
  const model::UncertaintyBox prior;
  auto widen = [&](double covered, double prior_value) {
    return std::min(0.95, std::max({covered, options.widen_factor * covered, prior_value}));
  };
  std::ostringstream s;
  const bool* flags[2] = {coverage->uncovered_near_null, coverage->uncovered_flow};
  const char* names[2] = {"phi_rel", "psi_rel"};
  const char* where[2] = {"near null", "at |u| >= 0.05 u_max"};
  double* fields[2] = {&out.phi_rel, &out.psi_rel};
  const double priors[2] = {prior.phi_rel, prior.psi_rel};
  for (int k = 0; k < 2; ++k) {
    if (!flags[k][0] && !flags[k][1]) continue;
    if (k == 0 && phi_absolute) continue;  // phi's bound is absolute: widened below
    const double before = *fields[k];
    *fields[k] = widen(before, priors[k]);
    s << (s.tellp() > 0 ? "; " : "") << names[k] << " " << Number(before)
      << (*fields[k] > before ? " -> " + Number(*fields[k]) : std::string(" kept"))
      << " (uncovered " << where[k] << " in chamber "
      << (flags[k][0] && flags[k][1] ? "P and N" : flags[k][0] ? "P" : "N") << ": max("
      << Number(options.widen_factor) << " x the envelope of the covered regions, the default "
      << "box's " << Number(priors[k]) << "), at most 0.95)";
  }
  // The leakage's absolute bound (--phi-bound absolute): near null the same rule, its prior the
  // default box's relative bound on the largest |phi| (what "phi +-15 %" allows at worst).
  if (phi_absolute && (coverage->uncovered_near_null[0] || coverage->uncovered_near_null[1])) {
    const double peak = std::max(PeakAbsPhi(m, 0), PeakAbsPhi(m, 1));
    const double before = out.phi_abs_kg_per_s;
    out.phi_abs_kg_per_s = std::max({before, options.widen_factor * before, prior.phi_rel * peak});
    s << (s.tellp() > 0 ? "; " : "") << "phi_abs " << Number(1e3 * before) << " g/s"
      << (out.phi_abs_kg_per_s > before ? " -> " + Number(1e3 * out.phi_abs_kg_per_s) + " g/s" : std::string(" kept"))
      << " (uncovered near null: max(" << Number(options.widen_factor)
      << " x the envelope of the covered regions, the default box's " << Number(prior.phi_rel)
      << " x the peak |phi| " << Number(1e3 * peak) << " g/s))";
  }
  coverage->widening = s.str();
  return out;
}

nlohmann::json CoverageToJson(const Coverage& c) {
  nlohmann::json j;
  j["assessed"] = c.assessed;
  j["operating"] = c.operating;
  if (!c.assessed) return j;
  j["definition"] = c.rule;
  j["operating_samples"] = c.operating_samples;
  j["log_samples"] = c.log_samples;
  j["u_edges_V"] = {-0.2 * c.u_max_V, -0.05 * c.u_max_V, 0.05 * c.u_max_V, 0.2 * c.u_max_V};
  nlohmann::json regions = nlohmann::json::array();
  for (const CoverageRegion& r : c.regions)
    regions.push_back({{"chamber", r.chamber == 0 ? "P" : "N"},
                       {"u", InputBinText(r.input, c.u_max_V)},
                       {"p_bar", {r.p_low_Pa / kBar, r.p_high_Pa / kBar}},
                       {"operating_share", r.operating_share},
                       {"log_share", r.log_share},
                       {"log_samples", r.log_samples},
                       {"bench_share", r.bench_share},
                       {"bench_points", r.bench_points},
                       {"uncovered", r.uncovered}});
  j["regions"] = regions;
  nlohmann::json uncovered = nlohmann::json::array();
  for (const CoverageFinding& f : c.uncovered)
    uncovered.push_back({{"chamber", f.chamber == 0 ? "P" : "N"},
                         {"u", InputBinText(f.input, c.u_max_V)},
                         {"p_bar", {f.p_low_Pa / kBar, f.p_high_Pa / kBar}},
                         {"operating_share", f.operating_share},
                         {"log_share", f.log_share},
                         {"bench_share", f.bench_share},
                         {"text", f.text}});
  j["uncovered"] = uncovered;
  auto chambers = [](const bool* flags) {
    nlohmann::json a = nlohmann::json::array();
    if (flags[0]) a.push_back("P");
    if (flags[1]) a.push_back("N");
    return a;
  };
  j["uncovered_near_null"] = chambers(c.uncovered_near_null);
  j["uncovered_flow"] = chambers(c.uncovered_flow);
  j["widening"] = c.widening;
  j["suggestion"] = c.suggestion;
  j["suggestion_note"] = c.suggestion_note;
  return j;
}

}  // namespace detail
}  // namespace pneumo::identify
