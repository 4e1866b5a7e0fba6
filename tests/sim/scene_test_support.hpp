// Helpers of the scene simulator's tests: a fresh temporary folder per test, the `percept` CLI run
// as a process, and readers of the files a recording holds that do not use the simulator's own
// parsing (truth.csv is split here; conditions.json searched by key).
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace percept::scene::test_support {

namespace fs = std::filesystem;

inline const fs::path kData = fs::path(PERCEPT_SOURCE_DIR) / ".." / "shared" / "data";
inline const fs::path kSpeech = kData / "audio" / "speech";
inline const fs::path kDishes = kData / "audio" / "noise" / "doing_the_dishes.wav";

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct CliResult {
  int code = -1;
  std::string out, err;
};

// A temporary folder named after the test, removed unless the test failed.
class SceneTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("percept_sim_" + std::to_string(::getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

  CliResult percept(const std::string& args) {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string command =
        "env -u PERCEPT_PLUGIN_PATH '" + std::string(PERCEPT_CLI) + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
    const int status = std::system(command.c_str());
    CliResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }

  fs::path dir_;
};

inline std::string show(const CliResult& r) {
  return "exit " + std::to_string(r.code) + "\n--- stdout:\n" + r.out + "--- stderr:\n" + r.err;
}

// truth.csv as a table of strings: header name -> column of cells.
inline std::map<std::string, std::vector<std::string>> read_csv_columns(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::vector<std::string> header;
  std::map<std::string, std::vector<std::string>> out;
  auto split = [](const std::string& s) {
    std::vector<std::string> cells;
    std::string cell;
    std::stringstream ss(s);
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (!s.empty() && s.back() == ',') cells.emplace_back();
    return cells;
  };
  if (std::getline(in, line)) header = split(line);
  while (std::getline(in, line)) {
    const auto cells = split(line);
    for (std::size_t i = 0; i < header.size(); ++i) out[header[i]].push_back(i < cells.size() ? cells[i] : "");
  }
  return out;
}

// The text after `"key": ` in a JSON document, up to the next comma or line end (numbers, strings).
inline std::string json_field(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\": ");
  if (at == std::string::npos) return "";
  const auto begin = at + key.size() + 4;
  const auto end = json.find_first_of(",\n", begin);
  return json.substr(begin, end - begin);
}

// The numbers of the array after `"key": ` in a JSON document.
inline std::vector<double> json_numbers(const std::string& json, const std::string& key) {
  std::vector<double> out;
  const auto at = json.find("\"" + key + "\": [");
  if (at == std::string::npos) return out;
  std::stringstream ss(json.substr(at + key.size() + 5, json.find(']', at) - at - key.size() - 5));
  for (std::string cell; std::getline(ss, cell, ',');) out.push_back(std::stod(cell));
  return out;
}

}  // namespace percept::scene::test_support
