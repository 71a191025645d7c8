#include "gnuplot.hpp"

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pneumo/model/atomic_file.hpp"

namespace pneumo::validate::detail {

std::string ScriptPreamble() {
  return "if (!exists('png_scale')) png_scale = 1.0\n";
}

std::string Figure(const std::string& name, int width, int height, const std::string& body) {
  const std::string size = std::to_string(width) + "*png_scale, " + std::to_string(height) + "*png_scale";
  std::string gp = "\n# figure: " + name + "\n";
  gp += "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
        "  set terminal pngcairo size " + size + " enhanced font 'Sans,'.sprintf('%.0f', 11*sqrt(png_scale))\n"
        "} else {\n"
        "  set terminal png size " + size + "\n"
        "}\n";
  gp += "set output " + Quoted(name + ".png") + "\nreset\nset grid\n" + body + "set output\n";
  gp += "set terminal svg size " + std::to_string(width) + "," + std::to_string(height) +
        " dynamic enhanced font 'Sans,11' background rgb 'white'\n";
  gp += "set output " + Quoted(name + ".svg") + "\nreset\nset grid\n" + body + "set output\n";
  return gp;
}

std::vector<std::string> FigureFiles(const std::vector<std::string>& names) {
  std::vector<std::string> files;
  for (const std::string& n : names) {
    files.push_back(n + ".png");
    files.push_back(n + ".svg");
  }
  return files;
}

std::string Quoted(std::string_view text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

PlotOutcome RunGnuplot(const std::string& dir, const std::string& name, const std::string& script,
                       const std::vector<std::string>& files, const std::string& gnuplot) {
  namespace fs = std::filesystem;
  model::WriteFileAtomically((fs::path(dir) / name).string(), script);
  for (const std::string& file : files) fs::remove(fs::path(dir) / file);
  const std::string command = "cd " + ShellQuote(dir) + " && " + ShellQuote(gnuplot) + " " +
                              ShellQuote(name) + " > gnuplot.log 2>&1";
  const int status = std::system(command.c_str());
  PlotOutcome out;
  if (status == -1) {
    out.message = "could not start a shell to run gnuplot";
    return out;
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code != 0) {
    std::string log;
    try {
      log = model::ReadWholeFile((fs::path(dir) / "gnuplot.log").string());
    } catch (const std::exception&) {
    }
    if (log.size() > 400) log = log.substr(0, 400) + "...";
    out.message = code == 127 ? "gnuplot was not found (\"" + gnuplot + "\"): install gnuplot to get the plots"
                              : "gnuplot failed (exit " + std::to_string(code) + "): " + log;
    return out;
  }
  for (const std::string& file : files) {
    std::error_code ec;
    if (!fs::exists(fs::path(dir) / file, ec) || fs::file_size(fs::path(dir) / file, ec) == 0) {
      out.message = "gnuplot ran but did not write " + file + " (see gnuplot.log)";
      return out;
    }
  }
  out.ok = true;
  return out;
}

}  // namespace pneumo::validate::detail
