// The human side of a validation: a Markdown report with PNG plots (gnuplot), and the files of
// one replayed sample.
//
// Report directory:
//   report.md                the verdict, the setup, a table per rule and per metric, the worst
//                            runs (with the command that replays each), the worst-case search
//   error_vs_time.png        y - y_ref vs t: nominal run, worst run, worst case found, and the
//                            5-95 % and min-max envelopes over the runs kept (paper, fig. 4, 6)
//   control_vs_time.png      u vs t, the same curves (paper, fig. 5)
//   hist_max_error.png       histogram of max |e| over runs, with the spec's limit
//   hist_chattering.png      histogram of RMS du over runs, with the spec's limit
//   max_error_vs_mass.png    max |e| of each run against its true mass, failing runs marked
//   *.dat, plots.gp          the data and the script, to re-plot by hand
//   gnuplot.log              gnuplot's output
// When gnuplot is missing or fails, the report says so at the top (and everything else is written).
#pragma once

#include <string>
#include <vector>

#include "pneumo/validate/closed_loop.hpp"
#include "pneumo/validate/spec.hpp"
#include "pneumo/validate/validation.hpp"

namespace pneumo::validate {

struct ReportOptions {
  std::string gains_path{};
  std::string box_source{};
  std::string command_line{};     // how the validation was run, for the report
  std::string replay_hint{};      // flags that replay needs besides --replay K (runs, seed...)
  std::string gnuplot{"gnuplot"};
};

struct ReportOutcome {
  std::string markdown_path;
  std::vector<std::string> pngs;  // written
  bool plots_ok{};
  std::string plot_message;       // why not
};

// Creates `dir` if needed. Envelopes use result.monte_carlo.traces (the runs kept).
ReportOutcome WriteReport(const std::string& dir, const ValidationResult& result, const Spec& spec,
                          const ReportOptions& options);

// One sample alone: DIR/sample_K.csv (pneumo.log/1 with y_ref, what the controller measured),
// sample_K.dat (with the true position), sample_K_error.png, sample_K_control.png, sample_K.md.
ReportOutcome WriteReplay(const std::string& dir, const Scenario& scenario, const Spec& spec,
                          const RunRecord& run, const Trace& trace, const ReportOptions& options);

}  // namespace pneumo::validate
