// Running gnuplot on a script written into a report directory (private to validate).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace pneumo::validate::detail {

struct PlotOutcome {
  bool ok{};
  std::string message;  // why not, for the report: "gnuplot not found", "exit 1: ..."
};

// The first lines of a script: `png_scale` (1 unless set, as `gnuplot -e 'png_scale=0.8' plots.gp`
// does for the README's small copies) scales every PNG and its font.
std::string ScriptPreamble();

// One figure rendered twice from one body: NAME.png (pngcairo when the gnuplot has it, else png)
// and NAME.svg, `width` x `height` pixels at png_scale 1. Each rendering starts from `reset` and a
// grid, so no setting leaks from one figure into the next. A "# figure: NAME" line opens it.
std::string Figure(const std::string& name, int width, int height, const std::string& body);

// The files Figure() writes for each name: NAME.png and NAME.svg.
std::vector<std::string> FigureFiles(const std::vector<std::string>& names);

// Text as a gnuplot single-quoted string ('' stands for a quote). Text that may hold a file name
// is set `noenhanced` beside it, else each _ would make the next character a subscript.
std::string Quoted(std::string_view text);

// Writes `script` as DIR/NAME, runs `gnuplot NAME` in DIR (output to DIR/gnuplot.log), and checks
// that every expected file exists and is not empty.
PlotOutcome RunGnuplot(const std::string& dir, const std::string& name, const std::string& script,
                       const std::vector<std::string>& files, const std::string& gnuplot = "gnuplot");

// A value as a shell word in single quotes.
std::string ShellQuote(const std::string& s);

}  // namespace pneumo::validate::detail
