// A file a sink writes. Its folder is created, every failure names the path, and the destructor
// closes it, so a run that fails still leaves complete lines behind (write whole lines at a time).
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace percept {

class OutputFile {
 public:
  OutputFile() = default;
  // Opens `path` for writing (truncating it); throws NodeError naming the path on failure.
  explicit OutputFile(std::string path);
  ~OutputFile();
  OutputFile(OutputFile&& other) noexcept;
  OutputFile& operator=(OutputFile&& other) noexcept;
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  void write(std::string_view text);
  void close();
  bool is_open() const { return file_ != nullptr; }
  const std::string& path() const { return path_; }

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
};

// Writes `content` as the whole of `path` (folder created); throws NodeError naming the path.
void write_text_file(const std::string& path, std::string_view content);

}  // namespace percept
