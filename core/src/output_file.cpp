#include "percept/output_file.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>
#include <utility>

#include "percept/node.hpp"

namespace percept {

namespace {

std::mutex g_open_mutex;
std::set<std::string>& open_paths() {
  static std::set<std::string> paths;
  return paths;
}

}  // namespace

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  const std::filesystem::path p(path_);
  std::error_code ec;
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
  if (ec) throw NodeError(fmt::format("cannot create the folder of '{}': {}", path_, ec.message()));
  // Devices (/dev/null for outputs nobody wants) may be shared; files may not.
  const auto status = std::filesystem::status(p, ec);
  if (!std::filesystem::exists(status) || std::filesystem::is_regular_file(status)) {
    std::string key = std::filesystem::weakly_canonical(std::filesystem::absolute(p), ec).string();
    if (ec) key = std::filesystem::absolute(p).lexically_normal().string();
    std::lock_guard lock(g_open_mutex);
    if (!open_paths().insert(key).second)
      throw NodeError(fmt::format("'{}' is already being written by another output of this run: give each sink its own path", path_));
    claimed_ = key;
  }
  file_ = std::fopen(path_.c_str(), "w");
  if (file_ == nullptr) {
    const int error = errno;
    release();
    throw NodeError(fmt::format("cannot write '{}': {}", path_, std::strerror(error)));
  }
  // Unbuffered: stdio would pass a full buffer on mid-line; pending_ is handed over whole instead.
  std::setvbuf(file_, nullptr, _IONBF, 0);
  stored_at_ = std::chrono::steady_clock::now();
}

OutputFile::~OutputFile() { release(); }

OutputFile::OutputFile(OutputFile&& other) noexcept
    : file_(std::exchange(other.file_, nullptr)),
      path_(std::move(other.path_)),
      claimed_(std::exchange(other.claimed_, {})),
      pending_(std::exchange(other.pending_, {})),
      stored_at_(other.stored_at_) {}

OutputFile& OutputFile::operator=(OutputFile&& other) noexcept {
  if (this != &other) {
    release();
    file_ = std::exchange(other.file_, nullptr);
    path_ = std::move(other.path_);
    claimed_ = std::exchange(other.claimed_, {});
    pending_ = std::exchange(other.pending_, {});
    stored_at_ = other.stored_at_;
  }
  return *this;
}

void OutputFile::release() noexcept {
  if (file_ != nullptr && !pending_.empty()) (void)std::fwrite(pending_.data(), 1, pending_.size(), file_);
  pending_.clear();
  if (file_ != nullptr) std::fclose(file_);
  file_ = nullptr;
  if (!claimed_.empty()) {
    std::lock_guard lock(g_open_mutex);
    open_paths().erase(claimed_);
    claimed_.clear();
  }
}

void OutputFile::write(std::string_view text) {
  if (file_ == nullptr) throw NodeError(fmt::format("write to '{}' after it was closed", path_));
  pending_.append(text);
  constexpr std::size_t kStoreAt = std::size_t{64} * 1024;
  if (pending_.size() >= kStoreAt || std::chrono::steady_clock::now() - stored_at_ >= std::chrono::seconds(1)) store();
}

void OutputFile::store() {
  stored_at_ = std::chrono::steady_clock::now();
  if (pending_.empty()) return;
  const bool written = std::fwrite(pending_.data(), 1, pending_.size(), file_) == pending_.size();
  const int error = errno;
  pending_.clear();
  if (!written) throw NodeError(fmt::format("cannot write '{}': {}", path_, std::strerror(error)));
}

void OutputFile::close() {
  if (file_ == nullptr) return release();
  std::string failure;
  try {
    store();
  } catch (const NodeError& e) {
    failure = e.what();
  }
  const bool closed = std::fclose(file_) == 0;
  const int error = errno;
  file_ = nullptr;
  release();
  if (!failure.empty()) throw NodeError(failure);
  if (!closed) throw NodeError(fmt::format("cannot write '{}': {}", path_, std::strerror(error)));
}

void write_text_file(const std::string& path, std::string_view content) {
  // Written beside and renamed over `path`: a process killed mid-write leaves the old file or none,
  // never half of one.
  const std::string part = path + ".part";
  std::error_code ec;
  try {
    OutputFile out(part);
    out.write(content);
    out.close();
  } catch (const NodeError&) {
    std::filesystem::remove(part, ec);  // a full disk leaves no stray half file
    throw;
  }
  std::filesystem::rename(part, path, ec);
  if (ec) {
    std::filesystem::remove(part, ec);
    throw NodeError(fmt::format("cannot write '{}': {}", path, ec.message()));
  }
}

}  // namespace percept
