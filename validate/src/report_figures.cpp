#include "report_figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "gnuplot.hpp"

namespace pneumo::validate::detail {

std::string F(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string F(const char* format, ...) {
  char buffer[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  return buffer;
}

namespace {

// A title of one or two plain-text lines: noenhanced, since it names files.
std::string PlainTitle(const std::string& line1, const std::string& line2 = "") {
  return Quoted(line1) + (line2.empty() ? "" : ".\"\\n\"." + Quoted(line2)) + " noenhanced";
}

std::string JoinCurves(const std::vector<std::string>& curves) {
  std::string s;
  for (const std::string& c : curves) s += (s.empty() ? "" : ", \\\n     ") + c;
  return s;
}

std::string Using(const TraceCurve& c, const std::string& columns, const std::string& with,
                  const std::string& title) {
  return Quoted(c.dat) + " using " + columns + " with " + with + " " + c.style + " title " + Quoted(title);
}

constexpr const char* kLimitColour = "'#c0392b'";

}  // namespace

Window MostSwitchingWindow(const std::vector<double>& t_s, const std::vector<double>& u_V, double length_s) {
  const std::size_t n = std::min(t_s.size(), u_V.size());
  if (n < 2) return {n ? t_s.front() : 0.0, n ? t_s.front() : 0.0};
  const double step_s = (t_s[n - 1] - t_s[0]) / static_cast<double>(n - 1);
  const auto span = static_cast<std::size_t>(std::lround(length_s / step_s));
  if (span == 0 || span >= n - 1) return {t_s.front(), t_s[n - 1]};
  // Sliding sum of |du| over `span` steps; the first largest wins.
  double sum = 0.0;
  for (std::size_t k = 0; k < span; ++k) sum += std::abs(u_V[k + 1] - u_V[k]);
  double best = sum;
  std::size_t best_start = 0;
  for (std::size_t start = 1; start + span < n; ++start) {
    sum += std::abs(u_V[start + span] - u_V[start + span - 1]) - std::abs(u_V[start] - u_V[start - 1]);
    if (sum > best + 1e-12) best = sum, best_start = start;
  }
  return {t_s[best_start], t_s[best_start + span]};
}

AxisRange RangeWithLimit(double lo, double hi, const std::optional<LimitLine>& limit, bool log_axis) {
  const double top = std::max(hi, limit ? limit->value : hi);
  if (log_axis) return {std::min(lo, limit ? limit->value : lo) / 1.15, 1.15 * top};
  return {std::min(0.0, 1.08 * lo), top > 0.0 ? 1.08 * top : 1.0};
}

std::string MarginText(const std::vector<double>& values, const LimitLine& limit) {
  const double worst = values.empty() ? 0.0 : *std::max_element(values.begin(), values.end());
  const auto above = std::count_if(values.begin(), values.end(), [&](double v) { return v > limit.value; });
  if (above == 0)
    return F("worst %.4g %s, %.0f %% of the %.4g %s limit (margin %.4g %s)", worst, limit.unit.c_str(),
             100.0 * worst / limit.value, limit.value, limit.unit.c_str(), limit.value - worst,
             limit.unit.c_str());
  return F("%td of %zu above the %.4g %s limit, worst %.4g %s", above, values.size(), limit.value,
           limit.unit.c_str(), worst, limit.unit.c_str());
}

std::string TimeFigures(const TimeFigureInput& in, const std::string& position,
                        const std::string& error, const std::string& control) {
  const TraceCurve& first = in.runs.front();
  std::string gp;

  // Position and reference: the reference wide and grey beneath, the runs on it.
  std::vector<std::string> p_curves = {Quoted(first.dat) +
                                       " using 1:4 with lines lw 5 lc rgb '#bbbbbb' title 'y_{ref}'"};
  for (const TraceCurve& c : in.runs) p_curves.push_back(Using(c, "1:($4 + $2)", "lines", "y, " + c.title));
  gp += Figure(position, 1000, 560,
               "set title " + PlainTitle(in.title + ": position y and reference y_ref (cf. the paper's fig. 2)",
                                         "(at this scale y covers y_ref: the tracking error is its own figure)") +
                   "\nset xlabel 't [s]'\nset ylabel 'position [mm]'\nset key below horizontal\nset bmargin 6\n"
                   "plot " + JoinCurves(p_curves) + "\n");

  // Tracking error, the reference on the right axis to show where the moves are.
  std::vector<std::string> e_curves, u_curves;
  if (!in.envelope_dat.empty()) {
    e_curves.push_back(Quoted(in.envelope_dat) + " using 1:2:6 with filledcurves lc rgb '#dde6f5' title " +
                       Quoted("min-max, " + in.envelope_title));
    e_curves.push_back("'' using 1:3:5 with filledcurves lc rgb '#a9bfe6' title '5-95 %'");
    u_curves.push_back(Quoted(in.envelope_dat) + " using 1:7:11 with filledcurves lc rgb '#dde6f5' title " +
                       Quoted("min-max, " + in.envelope_title));
    u_curves.push_back("'' using 1:8:10 with filledcurves lc rgb '#a9bfe6' title '5-95 %'");
  }
  for (const TraceCurve& c : in.runs) {
    e_curves.push_back(Using(c, "1:2", "lines", c.title));
    u_curves.push_back(Using(c, "1:3", "lines", c.title));
  }
  e_curves.push_back(Quoted(first.dat) +
                     " using 1:4 axes x1y2 with lines lw 1.5 lc rgb '#777777' dt 3 title 'y_{ref} (right axis)'");
  gp += Figure(error, 1000, 560,
               "set title " + PlainTitle(in.title + ": tracking error y - y_ref (cf. the paper's fig. 4 and 6)") +
                   "\nset xlabel 't [s]'\nset ylabel 'y - y_{ref} [mm]'\nset y2label 'y_{ref} [mm]'\n"
                   "set y2tics\nset ytics nomirror\nset key below horizontal\nset bmargin 7\n"
                   "plot " + JoinCurves(e_curves) + "\n");

  // Control input: the whole run with its +-u_max lines and the zoomed stretch marked, then the
  // stretch alone, drawn as the zero-order hold the valve sees.
  const double U = in.u_max_V;
  std::string c = "set multiplot layout 2,1 title " +
                  PlainTitle(in.title + ": control input u (cf. the paper's fig. 5)") + "\n";
  c += "set ylabel 'u [V]'\n";  // t [s] under the second panel only: the key is under the first
  c += F("set yrange [%.6g:%.6g]\n", -1.2 * U, 1.2 * U);
  c += F("set arrow 1 from graph 0, first %.6g to graph 1, first %.6g nohead dt 2 lw 1.5 lc rgb '#000000' front\n", U, U);
  c += F("set arrow 2 from graph 0, first %.6g to graph 1, first %.6g nohead dt 2 lw 1.5 lc rgb '#000000' front\n", -U, -U);
  c += F("set label 1 '+u_{max} = %.4g V' at graph 0.005, first %.6g offset 0,-0.9 front\n", U, U);
  c += F("set label 2 '-u_{max}' at graph 0.005, first %.6g offset 0,0.9 front\n", -U);
  c += F("set object 1 rect from %.6g, graph 0 to %.6g, graph 1 behind fc rgb '#f6e3bd' fs solid noborder\n",
         in.zoom_from_s, in.zoom_to_s);
  // Beside the marked stretch, on the side with room, between the data and +u_max.
  if (in.zoom_to_s < 0.8 * in.duration_s)
    c += F("set label 3 'zoomed below' at %.6g, graph 0.8 offset 0.5,0 tc rgb '#8a6d1f'\n", in.zoom_to_s);
  else
    c += F("set label 3 'zoomed below' at %.6g, graph 0.8 right offset -0.5,0 tc rgb '#8a6d1f'\n", in.zoom_from_s);
  c += "set key below horizontal\n";
  c += F("set xrange [0:%.6g]\n", in.duration_s);
  c += "set title 'the whole run'\n";
  c += "plot " + JoinCurves(u_curves) + "\n";
  c += "unset object 1\nunset label 3\nset key off\nset xlabel 't [s]'\n";
  c += F("set title 't = %.3f-%.3f s, where u switches most (one step per sample)'\n", in.zoom_from_s, in.zoom_to_s);
  c += F("set xrange [%.6g:%.6g]\n", in.zoom_from_s, in.zoom_to_s);
  std::vector<std::string> z_curves;
  for (const TraceCurve& run : in.runs) z_curves.push_back(Using(run, "1:3", "steps", run.title));
  c += "plot " + JoinCurves(z_curves) + "\nunset multiplot\n";
  gp += Figure(control, 1000, 820, c);
  return gp;
}

std::string HistogramFigure(const HistogramInput& in) {
  const auto [lo_it, hi_it] = std::minmax_element(in.values.begin(), in.values.end());
  const double lo = *lo_it, hi = *hi_it;
  const AxisRange x = RangeWithLimit(lo, hi, in.limit, in.log_x);
  std::string h = "set title " + PlainTitle(in.title + (in.log_x ? " (log axis: outliers)" : ""),
                                            in.limit ? MarginText(in.values, *in.limit) : "no spec limit") + "\n";
  h += "set xlabel '" + in.xlabel + "'\nset ylabel 'runs'\nset style fill solid 0.7 border -1\n";
  if (in.log_x) h += "set logscale x\n";
  // Room above the tallest bar for the limit's label.
  h += F("set xrange [%.6g:%.6g]\nset yrange [0:*]\nset offsets 0, 0, graph 0.12, 0\n", x.lo, x.hi);
  if (in.limit) {
    const double L = in.limit->value;
    h += F("set arrow 1 from %.6g, graph 0 to %.6g, graph 1 nohead lw 2 lc rgb %s front\n", L, L, kLimitColour);
    h += F("set label 1 'spec limit %.4g %s' at %.6g, graph 0.96 right offset -0.5,0 tc rgb %s front\n", L,
           in.limit->unit.c_str(), L, kLimitColour);
  }
  const std::string plot = "plot " + Quoted(in.dat) + " using 1:2:3 with boxes lc rgb '#4a76c9' notitle\n";
  const bool inset = !in.log_x && hi < 0.4 * x.hi && hi > lo;
  if (!inset) return h + plot;
  // The data fill the left of the axis: the same bars again on their own range, in the space
  // between them and the limit.
  const double pad = (hi - lo) / 40.0;
  h += "set multiplot\n" + plot;
  h += "unset arrow 1\nunset label 1\nunset xlabel\nunset ylabel\n";
  h += "set title 'the runs on their own range'\n";
  h += "set origin 0.46,0.3\nset size 0.42,0.5\n";
  h += "set object 1 rect from screen 0.46,0.3 to screen 0.88,0.8 behind fc rgb 'white' fs solid 1.0 "
       "border lc rgb '#888888'\n";
  h += F("set xrange [%.6g:%.6g]\n", lo - pad, hi + pad);
  return h + plot + "unset multiplot\n";
}

std::string ErrorMassFigure(const std::string& title, const std::vector<double>& max_error_mm,
                            const std::optional<LimitLine>& limit, bool any_failing) {
  const auto [lo_it, hi_it] = std::minmax_element(max_error_mm.begin(), max_error_mm.end());
  const double hi = *hi_it;
  const AxisRange y = RangeWithLimit(*lo_it, hi, limit, /*log_axis=*/false);
  std::string s = "set title " + PlainTitle(title, limit ? MarginText(max_error_mm, *limit) : "no spec limit") + "\n";
  s += "set xlabel 'true mass [kg]'\nset ylabel 'max |y - y_{ref}| [mm]'\nset key below horizontal\nset bmargin 6\n";
  s += F("set yrange [%.6g:%.6g]\n", y.lo, y.hi);
  if (limit) {
    s += F("set arrow 1 from graph 0, first %.6g to graph 1, first %.6g nohead lw 2 lc rgb %s front\n",
           limit->value, limit->value, kLimitColour);
    s += F("set label 1 'spec limit %.4g %s' at graph 0.99, first %.6g right offset 0,0.6 tc rgb %s front\n",
           limit->value, limit->unit.c_str(), limit->value, kLimitColour);
  }
  std::string plot = "plot 'runs.dat' using 2:($6 == 1 ? $3 : 1/0) with points pt 7 ps 0.5 lc rgb '#4a76c9' title 'passes'";
  if (any_failing)
    plot += ", \\\n     '' using 2:($6 == 0 ? $3 : 1/0) with points pt 7 ps 0.7 lc rgb '#c0392b' title 'fails'";
  plot += "\n";
  if (hi >= 0.3 * y.hi) return s + plot;
  // The runs lie along the bottom: again on their own range, above them.
  s += "set multiplot\n" + plot;
  s += "unset arrow 1\nunset label 1\nunset xlabel\nunset ylabel\nset key off\nset bmargin\n";
  s += "set title 'the runs on their own range'\n";
  s += "set origin 0.1,0.33\nset size 0.86,0.42\n";
  s += "set object 1 rect from screen 0.1,0.33 to screen 0.96,0.75 behind fc rgb 'white' fs solid 1.0 "
       "border lc rgb '#888888'\n";
  s += F("set yrange [0:%.6g]\n", 1.1 * hi);
  return s + plot + "unset multiplot\n";
}

}  // namespace pneumo::validate::detail
