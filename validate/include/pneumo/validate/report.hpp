// The human side of a validation: a Markdown report with figures (gnuplot, each as PNG and SVG),
// and the files of one replayed sample.
//
// Report directory (each figure NAME.png and NAME.svg; every title names the gains file and runs):
//   report.md                the verdict, the setup, a table per rule and per metric, the worst
//                            runs (with the command that replays each), the worst-case search
//   position_vs_time         y and y_ref vs t: the nominal run, the worst run, the worst case found
//   error_vs_time            y - y_ref vs t: the same runs, and the 5-95 % and min-max envelopes
//                            over the runs kept (paper, fig. 4, 6)
//   control_vs_time          u vs t with its +-u_max lines (paper, fig. 5), and a second panel on
//                            the 0.25 s where the nominal u varies most, as the zero-order hold
//   hist_max_error           histogram of max |e| over runs
//   hist_chattering          histogram of the vibration (RMS of v - v_ref above 10 Hz) over runs
//   max_error_vs_mass        max |e| of each run against its true mass, failing runs marked
//                            (the three: the spec's limit always on scale, the margin in the
//                            title, an inset on the data's own range when the limit squashes them)
//   *.dat, plots.gp          the data and the script, to re-plot by hand
//                            (`gnuplot -e 'png_scale=0.8' plots.gp` scales the PNGs)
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
  std::vector<std::string> pngs;  // written, with an SVG of each of the same name
  std::vector<std::string> svgs;
  bool plots_ok{};
  std::string plot_message;       // why not
};

// Creates `dir` if needed. Envelopes use result.monte_carlo.traces (the runs kept).
ReportOutcome WriteReport(const std::string& dir, const ValidationResult& result, const Spec& spec,
                          const ReportOptions& options);

// One sample alone: DIR/sample_K.csv (pneumo.log/1 with y_ref, what the controller measured),
// sample_K.dat (with the true position), the figures sample_K_position, sample_K_error and
// sample_K_control (as in the report; PNG and SVG), sample_K.md.
ReportOutcome WriteReplay(const std::string& dir, const Scenario& scenario, const Spec& spec,
                          const RunRecord& run, const Trace& trace, const ReportOptions& options);

}  // namespace pneumo::validate
