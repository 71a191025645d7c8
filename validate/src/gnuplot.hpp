// Running gnuplot on a script written into a report directory (private to validate).
#pragma once

#include <string>
#include <vector>

namespace pneumo::validate::detail {

struct PlotOutcome {
  bool ok{};
  std::string message;  // why not, for the report: "gnuplot not found", "exit 1: ..."
};

// The first lines of a script: a PNG terminal (pngcairo when the gnuplot has it, else png).
std::string PngPreamble();

// Writes `script` as DIR/NAME, runs `gnuplot NAME` in DIR (output to DIR/gnuplot.log), and checks
// that every expected PNG exists and is not empty.
PlotOutcome RunGnuplot(const std::string& dir, const std::string& name, const std::string& script,
                       const std::vector<std::string>& pngs, const std::string& gnuplot = "gnuplot");

// A value as a shell word in single quotes.
std::string ShellQuote(const std::string& s);

}  // namespace pneumo::validate::detail
