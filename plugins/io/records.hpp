// Flattens a message into named text cells, one row per record, through its describe(): shared by
// the CSV and JSON-lines sinks so both write the same fields with the same number formatting.
#pragma once

#include <string>
#include <vector>

#include "percept/packet.hpp"
#include "percept/text_quoting.hpp"

namespace percept::io {

struct Cell {
  std::string name;
  std::string text;  // CSV form; empty when unknown (NaN)
  std::string json;  // JSON form: number, true/false, null or a quoted string
};
using Record = std::vector<Cell>;

std::vector<Record> records_of(const Packet& packet);

}  // namespace percept::io
