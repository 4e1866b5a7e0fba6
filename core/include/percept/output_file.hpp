// A file a sink writes. Its folder is created, every failure names the path, and the destructor
// closes it, so a run that fails still leaves complete lines behind (write whole lines at a time).
// Writes are buffered here and reach the file in whole write() calls, at the first write a second or
// more after the last (or at 64 KiB): a run killed outright (SIGKILL, a crash, a power cut) still
// leaves whole lines, all but those written since the last store (about its last second when the sink
// writes at least once a second; with no timer, a sparse sink's last line waits for the next write).
// close() reports what could not be stored (a full
// disk); two OutputFiles open on one path at once (two sinks of a pipeline given the same file) are an
// error at the second open.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>
#include <string_view>

namespace percept {

class OutputFile {
 public:
  OutputFile() = default;
  // Opens `path` for writing (truncating it); throws NodeError naming the path on failure or when
  // another OutputFile of this process has it open.
  explicit OutputFile(std::string path);
  ~OutputFile();
  OutputFile(OutputFile&& other) noexcept;
  OutputFile& operator=(OutputFile&& other) noexcept;
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  void write(std::string_view text);
  // Flushes and closes; throws NodeError naming the path when the data could not all be stored.
  void close();
  bool is_open() const { return file_ != nullptr; }
  const std::string& path() const { return path_; }

 private:
  void release() noexcept;  // stores what it can and closes without reporting, for the destructor
  void store();             // writes the pending text to the file; throws NodeError naming the path

  std::FILE* file_ = nullptr;
  std::string path_, claimed_;  // claimed_: the absolute path held in the process-wide set of open files
  std::string pending_;         // whole lines not yet written to the file
  std::chrono::steady_clock::time_point stored_at_{};
};

// Writes `content` as the whole of `path` (folder created), all at once: a reader sees the old file
// or the new one, never part of it. Throws NodeError naming the path.
void write_text_file(const std::string& path, std::string_view content);

}  // namespace percept
