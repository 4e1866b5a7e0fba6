// Problems found in a pipeline before anything runs, reported all at once, in file order.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace percept {

struct SourceLocation {
  std::string file;
  int line = 0;           // 1-based; 0 when unknown
  int column = 0;         // 1-based
  std::string yaml_path;  // e.g. nodes.doa.params.mic_distance
};

struct Diagnostic {
  SourceLocation where;
  std::string message;
  std::string fix;  // what to do about it; may be empty
};

class Diagnostics {
 public:
  void error(SourceLocation where, std::string message, std::string fix = {});
  bool empty() const { return items_.empty(); }
  std::size_t size() const { return items_.size(); }
  const std::vector<Diagnostic>& items() const { return items_; }
  // Every problem as `file:line:column: error: …`, in file order, then a count line.
  std::string format() const;
  // The same without the count line ("N errors; nothing was run."), for a file read inside a node.
  std::string format_problems() const;

 private:
  std::vector<Diagnostic> items_;
};

// Thrown by the loader and the graph builder when a pipeline is not valid.
class InvalidPipeline : public std::runtime_error {
 public:
  explicit InvalidPipeline(Diagnostics d) : std::runtime_error(d.format()), diagnostics_(std::move(d)) {}
  const Diagnostics& diagnostics() const { return diagnostics_; }

 private:
  Diagnostics diagnostics_;
};

// The closest candidates to `word` by edit distance (for "did you mean" hints).
std::vector<std::string> nearest_names(const std::string& word, const std::vector<std::string>& candidates, std::size_t max_results = 3);
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace percept
