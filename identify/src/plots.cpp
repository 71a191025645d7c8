// --plot: data files and one gnuplot script per figure, rendered to PNG and SVG by the gnuplot
// binary: per log (fitted and held out) the pressures, whole and zoomed, and their residuals;
// the static flow of each chamber with the bench's points.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "pneumo/identify/report.hpp"
#include "pneumo/model/actuator.hpp"

namespace pneumo::identify {
namespace {

// A gnuplot single-quoted string ('' for a quote). Text naming a file is set `noenhanced` beside
// it, else each _ would make the next character a subscript.
std::string Quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "''";
    else out += c;
  }
  return out + "'";
}

std::ofstream Open(const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
  out.precision(10);
  return out;
}

void Render(const std::filesystem::path& script) {
  const std::string command = "gnuplot " + Quoted(script.string()) + " 2>&1";
  const int rc = std::system(command.c_str());
  if (rc != 0)
    throw std::runtime_error("gnuplot failed on " + script.string() + " (exit status " +
                             std::to_string(rc) + "); is gnuplot installed?");
}

// Writes DIR/NAME.gp, which draws `body` twice, as NAME.png (pngcairo when the gnuplot has it)
// and NAME.svg, each rendering from `reset`; renders it and adds both files to *written.
// `gnuplot -e 'png_scale=0.8' NAME.gp` scales the PNG.
void WriteFigure(const std::filesystem::path& dir, const std::string& name, int width, int height,
                 const std::string& body, std::vector<std::string>* written) {
  const std::filesystem::path png = dir / (name + ".png"), svg = dir / (name + ".svg");
  const std::filesystem::path gp = dir / (name + ".gp");
  const std::string size = std::to_string(width) + "*png_scale, " + std::to_string(height) + "*png_scale";
  {
    auto s = Open(gp);
    s << "if (!exists('png_scale')) png_scale = 1.0\n"
      << "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
      << "  set terminal pngcairo size " << size << " enhanced font 'Sans,'.sprintf('%.0f', 11*sqrt(png_scale))\n"
      << "} else {\n  set terminal png size " << size << "\n}\n"
      << "set output " << Quoted(png.string()) << "\nreset\nset grid\n" << body << "set output\n"
      << "set terminal svg size " << width << "," << height
      << " dynamic enhanced font 'Sans,11' background rgb 'white'\n"
      << "set output " << Quoted(svg.string()) << "\nreset\nset grid\n" << body << "set output\n";
  }
  Render(gp);
  written->push_back(png.string());
  written->push_back(svg.string());
}

// The `length_s` stretch where the model's pressures move most (largest sum of |dp| of both
// chambers): the zoomed panel of the pressure figure. The whole log when it is shorter.
std::pair<double, double> LivelyWindow(const PressureTrace& tr, double length_s) {
  const std::size_t n = tr.t_s.size();
  if (n < 2) return {n ? tr.t_s.front() : 0.0, n ? tr.t_s.front() : 1.0};
  const double step = (tr.t_s.back() - tr.t_s.front()) / static_cast<double>(n - 1);
  const auto span = static_cast<std::size_t>(std::lround(length_s / step));
  if (span == 0 || span >= n - 1) return {tr.t_s.front(), tr.t_s.back()};
  const auto move = [&](std::size_t k) {
    return std::abs(tr.p_P_model_Pa[k] - tr.p_P_model_Pa[k - 1]) + std::abs(tr.p_N_model_Pa[k] - tr.p_N_model_Pa[k - 1]);
  };
  double sum = 0.0;
  for (std::size_t k = 1; k <= span; ++k) sum += move(k);
  double best = sum;
  std::size_t best_start = 0;
  for (std::size_t start = 1; start + span < n; ++start) {
    sum += move(start + span) - move(start);
    if (sum > best + 1e-9) best = sum, best_start = start;
  }
  return {tr.t_s[best_start], tr.t_s[best_start + span]};
}

// The zoomed panel: 1.5 s, a few hundred samples, in which each pressure transient can be followed.
constexpr double kZoomLength_s = 1.5;

std::string Fixed(double v, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

// Measured and model pressures of one log over the whole log, then over its liveliest 1.5 s;
// then their residuals. `role`: "fitted" or "held out".
void WriteLogFigures(const std::filesystem::path& dir, const std::string& stem, const NamedLog& log,
                     const std::string& role, const LogFit* fit, const PressureTrace& tr,
                     std::vector<std::string>* written) {
  {
    auto data = Open(dir / (stem + ".dat"));
    data << "# t_s p_P_measured_bar p_P_model_bar p_N_measured_bar p_N_model_bar\n";
    for (std::size_t i = 0; i < tr.t_s.size(); ++i)
      data << tr.t_s[i] << ' ' << tr.p_P_Pa[i] / 1e5 << ' ' << tr.p_P_model_Pa[i] / 1e5 << ' '
           << tr.p_N_Pa[i] / 1e5 << ' ' << tr.p_N_model_Pa[i] / 1e5 << '\n';
  }
  const std::string data = Quoted((dir / (stem + ".dat")).string());
  const std::string fit_text =
      fit ? "NRMSE fit p_P " + Fixed(fit->p_P_fit_percent, 1) + " %, p_N " + Fixed(fit->p_N_fit_percent, 1) + " %"
          : std::string();
  const std::string title = Quoted(log.name + " (" + role + "): " + fit_text) + ".\"\\n\"." +
                            Quoted("pressure equations driven by the measured u, y, v") + " noenhanced";
  const auto [from, to] = LivelyWindow(tr, kZoomLength_s);
  // The model wide and light beneath, the measurements dark on it: lines over the whole log,
  // one dot per sample in the zoom.
  const auto curves = [&](const std::string& measured) {
    return data + " u 1:3 w l lw 4 lc rgb '#9dbbe3' t 'p_P model', " + data + " u 1:2 " + measured +
           " lc rgb '#1f4e99' t 'p_P measured', " + data + " u 1:5 w l lw 4 lc rgb '#f3bd8c' t 'p_N model', " +
           data + " u 1:4 " + measured + " lc rgb '#a04a00' t 'p_N measured'\n";
  };
  std::string p = "set multiplot layout 2,1 title " + title + "\n";
  // The key and no x label under the first panel (the second one says t [s]), so they do not meet.
  p += "set ylabel 'p [bar abs]'\nset key below horizontal\n";
  if (!tr.t_s.empty()) p += "set xrange [" + Fixed(tr.t_s.front(), 4) + ":" + Fixed(tr.t_s.back(), 4) + "]\n";
  p += "set title 'the whole log'\n";
  p += "set object 1 rect from " + Fixed(from, 3) + ", graph 0 to " + Fixed(to, 3) +
       ", graph 1 behind fc rgb '#f6e3bd' fs solid noborder\n";
  p += "plot " + curves("w l lw 1");
  p += "unset object 1\nset key off\nset xlabel 't [s]'\n";
  p += "set title 't = " + Fixed(from, 2) + "-" + Fixed(to, 2) + " s (shaded above), where the pressures move most'\n";
  p += "set xrange [" + Fixed(from, 4) + ":" + Fixed(to, 4) + "]\nplot " + curves("w p pt 7 ps 0.4") + "unset multiplot\n";
  WriteFigure(dir, stem + "_pressures", 1100, 820, p, written);

  std::string r = "set title " + Quoted(log.name + " (" + role + "): residuals, model - measured") + " noenhanced\n";
  r += "set xlabel 't [s]'\nset ylabel 'model - measured [bar]'\nset key below horizontal\nset bmargin 6\n";  if (!tr.t_s.empty()) r += "set xrange [" + Fixed(tr.t_s.front(), 4) + ":" + Fixed(tr.t_s.back(), 4) + "]\n";

  r += "plot " + data + " u 1:($3-$2) w l lc rgb '#1f4e99' t 'p_P', " + data +
       " u 1:($5-$4) w l lc rgb '#a04a00' t 'p_N'\n";
  WriteFigure(dir, stem + "_residuals", 1100, 560, r, written);
}

const LogFit* FitOf(const std::vector<LogFit>& fits, const std::string& name) {
  for (const LogFit& f : fits)
    if (f.name == name) return &f;
  return nullptr;
}

}  // namespace

std::vector<std::string> WritePlots(const IdentifyResult& result,
                                    const std::vector<NamedLog>& logs,
                                    const std::vector<NamedFlow>& flows,
                                    const IdentifyOptions& asked, const std::string& directory,
                                    const std::vector<NamedLog>& validation_logs) {
  // The model's pressures as the fit simulated them: u through the lag it used (estimated or
  // given), so the figures and the fit percentages beside them agree.
  IdentifyOptions options = asked;
  options.valve_lag_s = result.valve_lag_s;
  options.estimate_valve_lag = false;
  namespace fs = std::filesystem;
  const fs::path dir(directory);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(directory + ": cannot create the plot directory: " + ec.message());
  std::vector<std::string> written;
  for (std::size_t l = 0; l < logs.size(); ++l)
    WriteLogFigures(dir, "log" + std::to_string(l + 1), logs[l], "fitted", FitOf(result.logs, logs[l].name),
                    SimulatePressures(result.model, logs[l].log, options), &written);
  for (std::size_t l = 0; l < validation_logs.size(); ++l)
    WriteLogFigures(dir, "heldout" + std::to_string(l + 1), validation_logs[l], "held out",
                    FitOf(result.validation, validation_logs[l].name),
                    SimulatePressures(result.model, validation_logs[l].log, options), &written);
  // Flow characteristics: q(w, p) of the model for a few w, with the bench points.
  const model::ActuatorParams<double> a = model::ParamsOf(result.model);
  double u_max = 0.0;
  for (const auto& l : logs)
    for (double u : l.log.u_V) u_max = std::max(u_max, std::abs(u));
  for (int c = 0; c < 2; ++c) {
    const std::string chamber = c == 0 ? "P" : "N";
    const FlowChamber which = c == 0 ? FlowChamber::kP : FlowChamber::kN;
    // The curves at inputs the bench measured, so that each curve has its own points to meet;
    // without a bench, at the span of the logs' inputs.
    std::vector<double> levels;
    for (const auto& fl : flows)
      if (fl.chamber == which) levels.insert(levels.end(), fl.flow.u_V.begin(), fl.flow.u_V.end());
    std::sort(levels.begin(), levels.end());
    levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
    std::vector<double> ws;
    const double span = levels.empty() ? u_max : std::max(std::abs(levels.front()), std::abs(levels.back()));
    for (double target : {-1.0, -0.5, 0.0, 0.5, 1.0}) {
      double w = target * span;
      if (!levels.empty())
        w = *std::min_element(levels.begin(), levels.end(), [&](double x, double y) {
          return std::abs(x - target * span) < std::abs(y - target * span);
        });
      if (ws.empty() || w != ws.back()) ws.push_back(w);
    }
    // The pressures the logs visit: outside them only the bench constrains the fit.
    double visited_lo = 1e300, visited_hi = -1e300;
    for (const auto& l : logs)
      for (double p : c == 0 ? l.log.p_P_Pa : l.log.p_N_Pa)
        visited_lo = std::min(visited_lo, p), visited_hi = std::max(visited_hi, p);
    const fs::path curves = dir / ("flow_" + chamber + ".dat");
    {
      auto data = Open(curves);
      const auto& f = c == 0 ? a.flow_P : a.flow_N;
      for (int i = 0; i <= 100; ++i) {
        const double p = result.model.exhaust_pressure_Pa +
                         (result.model.supply_pressure_Pa - result.model.exhaust_pressure_Pa) * i / 100.0;
        data << p / 1e5;
        for (double w : ws) data << ' ' << model::MassFlow(f, w, p) * 1e3;
        data << '\n';
      }
    }
    // Bench points: p [bar], q [g/s], w [V], index of their curve (-1: an input without one).
    const fs::path bench = dir / ("bench_" + chamber + ".dat");
    bool any_bench = false;
    {
      auto data = Open(bench);
      for (const auto& fl : flows) {
        if (fl.chamber != which) continue;
        for (std::size_t i = 0; i < fl.flow.size(); ++i, any_bench = true) {
          const auto it = std::find(ws.begin(), ws.end(), fl.flow.u_V[i]);
          data << fl.flow.p_Pa[i] / 1e5 << ' ' << fl.flow.qm_kg_per_s[i] * 1e3 << ' '
               << fl.flow.u_V[i] << ' ' << (it == ws.end() ? -1 : it - ws.begin()) << '\n';
        }
      }
    }
    std::ostringstream f;
    f.precision(10);
    // bmargin: room for the x label and a key of two rows below it, apart.
    f << "set xlabel 'p [bar abs]'\nset ylabel 'q_m [g/s]'\nset key below horizontal\nset bmargin 7\n"
      << "set title " << Quoted("chamber " + chamber + ": identified static flow q(w, p), lines; flow bench, points") << "\n";
    if (visited_lo < visited_hi)
      f << "set object 1 rect from " << visited_lo / 1e5 << ", graph 0 to " << visited_hi / 1e5
        << ", graph 1 behind fc rgb '#eef3ea' fs solid noborder\n"
        << "set label 1 'pressures in the fitted logs' at " << 0.5 * (visited_lo + visited_hi) / 1e5
        << ", graph 0.97 center\n";
    // Dark, distinct colours (gnuplot's default fifth is a pale yellow).
    const char* colours[] = {"'#1f4e99'", "'#2e8b57'", "'#555555'", "'#d2691e'", "'#b22222'"};
    f << "plot ";
    for (std::size_t k = 0; k < ws.size(); ++k) {
      const std::string lc = std::string("lc rgb ") + colours[k % 5];
      f << (k ? ", " : "") << Quoted(curves.string()) << " u 1:" << k + 2 << " w l lw 2 " << lc
        << " t 'w = " << std::round(ws[k] * 100.0) / 100.0 << " V'";
      if (any_bench)
        f << ", " << Quoted(bench.string()) << " u 1:($4 == " << k << " ? $2 : 1/0) w p pt 7 ps 0.8 " << lc
          << " notitle";
    }
    if (any_bench)
      f << ", " << Quoted(bench.string())
        << " u 1:($4 < 0 ? $2 : 1/0) w p pt 7 ps 0.3 lc rgb '#aaaaaa' t 'bench, other inputs'";
    f << "\n";
    WriteFigure(dir, "flow_" + chamber, 1000, 700, f.str(), &written);
  }
  return written;
}

}  // namespace pneumo::identify
