#include "percept/output_file.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <utility>

#include "percept/node.hpp"

namespace percept {

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  const std::filesystem::path p(path_);
  std::error_code ec;
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
  if (ec) throw NodeError(fmt::format("cannot create the folder of '{}': {}", path_, ec.message()));
  file_ = std::fopen(path_.c_str(), "w");
  if (file_ == nullptr) throw NodeError(fmt::format("cannot write '{}': {}", path_, std::strerror(errno)));
}

OutputFile::~OutputFile() { close(); }

OutputFile::OutputFile(OutputFile&& other) noexcept : file_(std::exchange(other.file_, nullptr)), path_(std::move(other.path_)) {}

OutputFile& OutputFile::operator=(OutputFile&& other) noexcept {
  if (this != &other) {
    close();
    file_ = std::exchange(other.file_, nullptr);
    path_ = std::move(other.path_);
  }
  return *this;
}

void OutputFile::write(std::string_view text) {
  if (file_ == nullptr) throw NodeError(fmt::format("write to '{}' after it was closed", path_));
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size())
    throw NodeError(fmt::format("cannot write '{}': {}", path_, std::strerror(errno)));
}

void OutputFile::close() {
  if (file_ != nullptr) std::fclose(file_);
  file_ = nullptr;
}

void write_text_file(const std::string& path, std::string_view content) {
  OutputFile out(path);
  out.write(content);
  out.close();
}

}  // namespace percept
