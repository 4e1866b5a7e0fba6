// `percept simulate`: a scene file to a recording folder, or a whole data set (plugins/sim/scene).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>

namespace percept::cli {

// The subcommand, registered on `app`; dispatch() runs it when it was given.
class SimulateCommand {
 public:
  explicit SimulateCommand(CLI::App& app);
  std::optional<int> dispatch() const;

 private:
  int run() const;

  CLI::App* cmd_ = nullptr;
  CLI::Option* seed_option_ = nullptr;
  std::string scene_, dataset_, out_, data_;
  std::uint64_t seed_ = 0;
  bool quick_ = false;
  int jobs_ = 1;
};

}  // namespace percept::cli
