#include "scene/espeak.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <vector>

extern char** environ;

namespace percept::scene {

namespace fs = std::filesystem;

namespace {

fs::path find_espeak() {
  const char* path = std::getenv("PATH");
  std::string_view rest = path != nullptr ? path : "/usr/bin:/bin";
  while (!rest.empty()) {
    const auto colon = rest.find(':');
    const fs::path candidate = fs::path(std::string(rest.substr(0, colon))) / "espeak-ng";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    if (colon == std::string_view::npos) break;
    rest.remove_prefix(colon + 1);
  }
  return {};
}

// A temporary file that is removed when this goes out of scope.
class TempFile {
 public:
  explicit TempFile(const std::string& suffix) {
    std::string pattern = (fs::temp_directory_path() / ("percept_espeak_XXXXXX" + suffix)).string();
    const int fd = ::mkstemps(pattern.data(), static_cast<int>(suffix.size()));
    if (fd < 0) throw std::runtime_error("cannot create a temporary file for espeak-ng");
    ::close(fd);
    path_ = pattern;
  }
  ~TempFile() {
    std::error_code ec;
    fs::remove(path_, ec);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

}  // namespace

bool espeak_available() { return !find_espeak().empty(); }

MonoAudio synthesize(const EspeakRequest& request) {
  const fs::path exe = find_espeak();
  if (exe.empty())
    throw std::runtime_error(
        fmt::format("espeak-ng is not installed, so the text \"{}\" cannot be spoken; install it "
                    "(`apt-get install espeak-ng`) or give the utterance a recorded `file`",
                    request.text));
  TempFile wav(".wav"), log(".txt");
  std::vector<std::string> args = {
      exe.string(),        "-v", request.voice, "-s", std::to_string(request.speed), "-p", std::to_string(request.pitch), "-w",
      wav.path().string(), "--", request.text};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.path().c_str(), O_WRONLY | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) throw std::runtime_error(fmt::format("cannot run {}: {}", exe.string(), std::strerror(spawned)));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::ifstream in(log.path());
  std::stringstream messages;
  messages << in.rdbuf();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || fs::file_size(wav.path()) <= 44)
    throw std::runtime_error(fmt::format("espeak-ng failed to speak \"{}\" with voice '{}': {}", request.text, request.voice,
                                         messages.str().empty() ? "no audio was written" : messages.str()));
  return read_mono(wav.path());
}

}  // namespace percept::scene
