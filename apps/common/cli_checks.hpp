// Checks on option values that CLI11's own validators let through (and one on paths): NaN and infinities pass its
// range checks (every comparison with NaN is false), and "-5" wraps around into an unsigned
// option. Each runs on the text before conversion. Shared by pneumo, pneumo-rig and pneumo-run;
// CLI11 puts the flag's name before the message ("--mass: must be > 0, found -1").
#pragma once

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

#include <CLI/CLI.hpp>

namespace pneumo::apps {

inline CLI::Validator Finite() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || !std::isfinite(x)) return "must be a finite number, found '" + text + "'";
        return {};
      },
      "FINITE");
}

// Finite and > 0, said in those words (CLI::PositiveNumber prints a range up to DBL_MAX).
inline CLI::Validator Positive() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || !std::isfinite(x)) return "must be a finite number, found '" + text + "'";
        if (!(x > 0.0)) return "must be > 0, found " + text;
        return {};
      },
      "POSITIVE");
}

// Finite and in [lower, upper] (CLI::Range lets NaN through).
inline CLI::Validator FiniteRange(double lower, double upper) {
  return CLI::Validator(
      [lower, upper](std::string& text) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || !std::isfinite(x)) return "must be a finite number, found '" + text + "'";
        if (!(x >= lower && x <= upper))
          return "must be in [" + CLI::detail::to_string(lower) + ", " + CLI::detail::to_string(upper) +
                 "], found " + text;
        return {};
      },
      "IN [" + CLI::detail::to_string(lower) + ", " + CLI::detail::to_string(upper) + "]");
}

// `output` (written by `output_flag`) is not the file `input` (read through `input_flag`; empty:
// none), compared by identity (a hard link or another spelling is the same file).
inline void CheckNotTheInput(const std::string& output_flag, const std::string& output,
                             const std::string& input_flag, const std::string& input) {
  std::error_code ec;
  if (input.empty() || !std::filesystem::equivalent(output, input, ec) || ec) return;
  throw std::runtime_error(output_flag + ": " + output + " is also the " + input_flag +
                           " file (an input): refusing to overwrite it");
}

inline CLI::Validator NotNegative() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const auto first = text.find_first_not_of(" \t");
        if (first != std::string::npos && text[first] == '-') return "must not be negative, found " + text;
        return {};
      },
      "NOT NEGATIVE");
}

}  // namespace pneumo::apps
