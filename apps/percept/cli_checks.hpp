// Checks of command-line values that say what is wanted (CLI11's own name ranges in 309 digits).
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <string>

namespace percept::cli {

// CLI11's NonNegativeNumber names the range up to DBL_MAX in 309 digits; this says what is wanted.
inline const CLI::Validator kWholeNumberAtLeastZero(
    [](std::string& text) {
      std::size_t used = 0;
      long long value = -1;
      try {
        value = std::stoll(text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      return used == text.size() && value >= 0 ? std::string() : "'" + text + "' is not a whole number of 0 or more";
    },
    "INT>=0");

// CLI11's PositiveNumber has the same 309-digit bound.
inline const CLI::Validator kGreaterThanZero(
    [](std::string& text) {
      std::size_t used = 0;
      double value = 0;
      try {
        value = std::stod(text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      return used == text.size() && value > 0 && std::isfinite(value) ? std::string() : "'" + text + "' is not a number greater than 0";
    },
    "NUMBER>0");

// An empty folder name would silently mean the default one.
inline const CLI::Validator kNotEmpty(
    [](std::string& text) { return text.empty() ? std::string("an empty name; give a folder") : std::string(); }, "FOLDER");

}  // namespace percept::cli
