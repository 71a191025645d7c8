// What the data cannot tell: how the fitting logs and the flow bench cover each chamber's
// (u, p) plane, against where the operating trajectory goes (the nominal closed loop of the
// identified model tracking it), the regions that decide the fit but are barely visited, and
// the experiment that would visit them.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "pneumo/model/gains.hpp"
#include "pneumo/model/trajectory.hpp"

namespace pneumo::identify {

// Classes of the controller's u, the same for both chambers (a bench file of chamber N, whose u
// column is its valve's own input w = -u, counts at u = -w). Edges at 0.05 and 0.2 u_max (0.5
// and 2 V at 10 V): the classes whose flow residual the box charges to phi and to psi.
enum class InputBin { kNegativeLarge, kNegative, kNearNull, kPositive, kPositiveLarge };
inline constexpr int kInputBins = 5;

struct CoverageOptions {
  bool enabled{true};
  // The trajectory the gains will track; nullopt: the paper's (model::PaperTrajectory) for the
  // initial model's stroke.
  std::optional<model::Trajectory> trajectory;
  std::string trajectory_name;  // for the report; empty: "the paper's trajectory"
  // The law of the nominal closed loop: data/gains_hand_tuned.json's twisting settings.
  model::ControllerSettings controller{"twisting", 20.0, 80.0, 30.0, 0.004, 10.0};
  double decisive_share{0.05};    // operating share from which a region decides the fit
  double covered_ratio{0.25};     // logs' share needed, relative to the operating share
  std::size_t min_log_samples{100};
  // Bench points that cover a region by themselves: they are static and nearly noise-free (the
  // default bench, 13 pressures over 1.1-6.9 bar, has 2 or 3 per band and input).
  std::size_t min_bench_points{2};
  double widen_factor{2.0};  // an uncovered region's bound: this times the covered envelope
};

// One cell of the grid: an input class by a pressure band of 1 bar (absolute).
struct CoverageRegion {
  int chamber{};  // 0: P, 1: N
  InputBin input{};
  double p_low_Pa{}, p_high_Pa{};
  double operating_share{};  // of the chamber's operating samples
  double log_share{};        // of the fitting logs' samples
  std::size_t log_samples{};
  double bench_share{};      // of the chamber's bench points (0 without bench)
  std::size_t bench_points{};
  bool uncovered{};  // operating share >= decisive, and neither logs nor bench cover it
};

// Uncovered regions of one chamber and input class over adjacent pressure bands, merged.
struct CoverageFinding {
  int chamber{};
  InputBin input{};
  double p_low_Pa{}, p_high_Pa{};
  double operating_share{}, log_share{}, bench_share{};
  // "chamber N, |u| < 0.5 V, 3-5 bar: 2 % of samples (operating trajectory: 31 %)"
  std::string text;
};

struct Coverage {
  bool assessed{false};
  std::string operating;  // how the operating samples were made
  std::string rule;       // when a region counts as uncovered, with the options' numbers
  std::size_t operating_samples{}, log_samples{};
  double u_max_V{};
  std::vector<CoverageRegion> regions;  // the cells any operating, log or bench sample visits
  std::vector<CoverageFinding> uncovered;
  // Per chamber (0: P, 1: N): an uncovered near-null region (phi decides there), an uncovered
  // region with |u| >= 0.05 u_max (psi decides there).
  bool uncovered_near_null[2]{};
  bool uncovered_flow[2]{};
  std::string widening;    // the rule and what it changed in the box ("" when nothing)
  std::string suggestion;  // command line(s) of the experiment that would cover them
  std::string suggestion_note;
  bool ok() const { return assessed && uncovered.empty(); }
};

// "|u| < 0.5 V", "0.5 <= u < 2 V", "u >= 2 V", ... for `u_max_V`.
std::string InputBinText(InputBin bin, double u_max_V);

}  // namespace pneumo::identify
