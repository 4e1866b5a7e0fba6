// A PNG heat map of a likelihood table (style.md: pictures where people would rather look): one
// cell per entry, rows = the speaker's true bin (top: first bin), columns = the histogram bin, the
// colour scaled to the table's largest entry, bin edges in degrees along both axes.
#pragma once

#include <filesystem>
#include <string>

#include "likelihood_tables.hpp"

namespace percept::fusion {

// Throws std::runtime_error when the file cannot be written.
void write_heat_map(const Matrix& table, const std::vector<double>& edges_deg, const std::string& title, const std::filesystem::path& png);

}  // namespace percept::fusion
