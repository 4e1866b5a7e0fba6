// Quoting text for the two text formats every output of Percept uses: JSON (summary.json, JSON-lines
// sinks, metrics, scene descriptions) and CSV (RFC 4180). One implementation, so that a name with a
// quote or a control character comes out the same in every file.
#pragma once

#include <string>
#include <string_view>

namespace percept {

// `text` as a JSON string literal, quotes included; control characters escaped.
std::string json_quote(std::string_view text);
// `text` as a CSV cell: as it is, or in double quotes (inner quotes doubled) when it holds a comma, a
// quote or a line break.
std::string csv_quote(std::string_view text);

}  // namespace percept
