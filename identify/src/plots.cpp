// --plot: data files and one gnuplot script per figure, rendered to PNG by the gnuplot binary.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "pneumo/identify/report.hpp"
#include "pneumo/model/actuator.hpp"

namespace pneumo::identify {
namespace {

std::string Quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "'\\''";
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

}  // namespace

std::vector<std::string> WritePlots(const IdentifyResult& result,
                                    const std::vector<NamedLog>& logs,
                                    const std::vector<NamedFlow>& flows,
                                    const IdentifyOptions& options, const std::string& directory) {
  namespace fs = std::filesystem;
  const fs::path dir(directory);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(directory + ": cannot create the plot directory: " + ec.message());
  std::vector<std::string> written;
  for (std::size_t l = 0; l < logs.size(); ++l) {
    const PressureTrace tr = SimulatePressures(result.model, logs[l].log, options);
    const std::string stem = "log" + std::to_string(l + 1);
    {
      auto data = Open(dir / (stem + ".dat"));
      for (std::size_t i = 0; i < tr.t_s.size(); ++i)
        data << tr.t_s[i] << ' ' << tr.p_P_Pa[i] / 1e5 << ' ' << tr.p_P_model_Pa[i] / 1e5 << ' '
             << tr.p_N_Pa[i] / 1e5 << ' ' << tr.p_N_model_Pa[i] / 1e5 << '\n';
    }
    const std::string title = logs[l].name;
    for (const std::string kind : {"pressures", "residuals"}) {
      const fs::path png = dir / (stem + "_" + kind + ".png");
      const fs::path gp = dir / (stem + "_" + kind + ".gp");
      auto s = Open(gp);
      s << "set terminal png size 1200,700\nset output " << Quoted(png.string()) << "\n"
        << "set xlabel 't [s]'\nset grid\nset key outside top center horizontal\n"
        << "set title " << Quoted(title + ": " + kind + " (model driven by measured u, y, v)") << "\n";
      const std::string data = Quoted((dir / (stem + ".dat")).string());
      if (kind == "pressures") {
        s << "set ylabel 'p [bar abs]'\nplot " << data << " u 1:2 w l lw 1 t 'p_P measured', "
          << data << " u 1:3 w l lw 1 t 'p_P model', " << data
          << " u 1:4 w l lw 1 t 'p_N measured', " << data << " u 1:5 w l lw 1 t 'p_N model'\n";
      } else {
        s << "set ylabel 'model - measured [bar]'\nplot " << data
          << " u 1:($3-$2) w l t 'p_P', " << data << " u 1:($5-$4) w l t 'p_N'\n";
      }
      s.close();
      Render(gp);
      written.push_back(png.string());
    }
  }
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
    const fs::path png = dir / ("flow_" + chamber + ".png");
    const fs::path gp = dir / ("flow_" + chamber + ".gp");
    auto s = Open(gp);
    s << "set terminal png size 1000,700\nset output " << Quoted(png.string()) << "\n"
      << "set xlabel 'p [bar abs]'\nset ylabel 'q_m [g/s]'\nset grid\nset key outside right top\n"
      << "set title " << Quoted("chamber " + chamber + ": identified static flow q(w, p), lines; flow bench, points") << "\n";
    if (visited_lo < visited_hi)
      s << "set object 1 rect from " << visited_lo / 1e5 << ", graph 0 to " << visited_hi / 1e5
        << ", graph 1 behind fc rgb '#eef3ea' fs solid noborder\n"
        << "set label 1 'pressures in the logs' at " << 0.5 * (visited_lo + visited_hi) / 1e5
        << ", graph 0.97 center\n";
    s << "plot ";
    for (std::size_t k = 0; k < ws.size(); ++k) {
      s << (k ? ", " : "") << Quoted(curves.string()) << " u 1:" << k + 2 << " w l lw 2 lc " << k + 1
        << " t 'w = " << std::round(ws[k] * 100.0) / 100.0 << " V'";
      if (any_bench)
        s << ", " << Quoted(bench.string()) << " u 1:($4 == " << k << " ? $2 : 1/0) w p pt 7 ps 0.8 lc "
          << k + 1 << " notitle";
    }
    if (any_bench)
      s << ", " << Quoted(bench.string())
        << " u 1:($4 < 0 ? $2 : 1/0) w p pt 7 ps 0.3 lc rgb '#aaaaaa' t 'bench, other inputs'";
    s << "\n";
    s.close();
    Render(gp);
    written.push_back(png.string());
  }
  return written;
}

}  // namespace pneumo::identify
