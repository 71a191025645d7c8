#include "gnuplot.hpp"

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pneumo/model/atomic_file.hpp"

namespace pneumo::validate::detail {

std::string PngPreamble() {
  return "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
         "  set terminal pngcairo size 1000,560 enhanced font 'Sans,11'\n"
         "} else {\n"
         "  set terminal png size 1000,560\n"
         "}\n"
         "set grid\nset key top right\n";
}

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

PlotOutcome RunGnuplot(const std::string& dir, const std::string& name, const std::string& script,
                       const std::vector<std::string>& pngs, const std::string& gnuplot) {
  namespace fs = std::filesystem;
  model::WriteFileAtomically((fs::path(dir) / name).string(), script);
  for (const std::string& png : pngs) fs::remove(fs::path(dir) / png);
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
  for (const std::string& png : pngs) {
    std::error_code ec;
    if (!fs::exists(fs::path(dir) / png, ec) || fs::file_size(fs::path(dir) / png, ec) == 0) {
      out.message = "gnuplot ran but did not write " + png + " (see gnuplot.log)";
      return out;
    }
  }
  out.ok = true;
  return out;
}

}  // namespace pneumo::validate::detail
