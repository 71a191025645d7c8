// The gnuplot bodies of the report's figures (private to validate): position, tracking error and
// control input against time (the paper's fig. 4-6), histograms and the error-against-mass scatter
// with the spec limit on scale and the margin in the title.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace pneumo::validate::detail {

// printf into a std::string (at most 511 characters), for the report's text and scripts.
std::string F(const char* format, ...) __attribute__((format(printf, 1, 2)));

// A run drawn in the time figures: a file with TraceDat's columns (t, e [mm], u [V], y_ref [mm],
// y measured [mm], s), its line style and its key entry (enhanced text).
struct TraceCurve {
  std::string dat;
  std::string style;  // e.g. "lw 1.5 lc rgb '#1a7f37'"
  std::string title;
};

struct TimeFigureInput {
  std::string title;              // what and which run, plain text (file names stay as they are)
  std::vector<TraceCurve> runs;   // the first run also gives y_ref
  std::string envelope_dat;       // EnvelopeDat's file, or empty for none
  std::string envelope_title;     // key entry of the min-max band
  double u_max_V{};
  double zoom_from_s{}, zoom_to_s{};  // the stretch of the control figure's second panel
  double duration_s{};
};

// Bodies of three figures named `position`, `error` and `control` (Figure() from gnuplot.hpp).
std::string TimeFigures(const TimeFigureInput& in, const std::string& position,
                        const std::string& error, const std::string& control);

// The `length_s` stretch of a trace where u varies most (largest sum of |du| over its samples):
// the switching the control figure zooms on. The whole trace when it is shorter.
struct Window {
  double from_s{}, to_s{};
};
Window MostSwitchingWindow(const std::vector<double>& t_s, const std::vector<double>& u_V, double length_s);

// A spec limit in display units, for a figure.
struct LimitLine {
  double value{};
  std::string unit;  // "mm"
};

// The range of an axis that shows both the data [lo, hi] and the limit: [0, 1.08 max] on a linear
// axis (the quantities are magnitudes), [lo / 1.15, 1.15 max] on a log one.
struct AxisRange {
  double lo{}, hi{};
};
AxisRange RangeWithLimit(double lo, double hi, const std::optional<LimitLine>& limit, bool log_axis);

// "worst 0.574 mm, 19 % of the 3 mm limit" (or how many values exceed it).
std::string MarginText(const std::vector<double>& values, const LimitLine& limit);

struct HistogramInput {
  std::string dat;     // HistogramDat's file: centre, count, width
  std::string title;   // plain text
  std::string xlabel;  // enhanced text
  std::vector<double> values;  // display units, as binned
  std::optional<LimitLine> limit;
  bool log_x{};
};
// The limit always on scale; when the data would fill under 40 % of the axis, an inset repeats
// them on their own range.
std::string HistogramFigure(const HistogramInput& in);

// max |e| of each run (runs.dat: column 2 mass, 3 max |e| [mm], 6 pass) against its true mass, the
// limit on scale, an inset on the runs' own range when they would fill under 30 % of the axis.
// `any_failing`: some run breaks a rule (any rule: those are marked apart).
std::string ErrorMassFigure(const std::string& title, const std::vector<double>& max_error_mm,
                            const std::optional<LimitLine>& limit, bool any_failing);

}  // namespace pneumo::validate::detail
