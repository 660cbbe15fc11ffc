#include "process.hpp"
#include "test_paths.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace repmon::testing {

StartedProcess::StartedProcess(const std::string& program, const std::vector<std::string>& args) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  std::random_device seed_source;
  const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(seed_source());
  out_path_ = dir / ("repmon_out_" + tag);
  err_path_ = dir / ("repmon_err_" + tag);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addopen(&actions, 2, err_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  std::vector<std::string> storage = {program};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : storage) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) throw std::runtime_error("cannot start " + program);
  pid_ = pid;
}

StartedProcess::~StartedProcess() {
  if (!waited_) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
  std::error_code ignored;
  std::filesystem::remove(out_path_, ignored);
  std::filesystem::remove(err_path_, ignored);
}

void StartedProcess::Signal(int signal) const {
  ::kill(pid_, signal);
}

std::string StartedProcess::ErrSoFar() const {
  return ReadFile(err_path_);
}

ProcessResult StartedProcess::Wait() {
  int status = 0;
  waitpid(pid_, &status, 0);
  waited_ = true;
  ProcessResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = ReadFile(out_path_);
  result.err = ReadFile(err_path_);
  return result;
}

ProcessResult RunProcess(const std::string& program, const std::vector<std::string>& args) {
  return StartedProcess(program, args).Wait();
}

ProcessResult RunRepmonWithFileSizeLimit(const std::vector<std::string>& args,
                                         unsigned long bytes) {
  // The child inherits the limit at its start; the test process holds it only while spawning.
  struct Limit {
    struct rlimit saved {};
    explicit Limit(unsigned long bytes) {
      if (::getrlimit(RLIMIT_FSIZE, &saved) != 0) throw std::runtime_error("getrlimit failed");
      struct rlimit limited = saved;
      limited.rlim_cur = std::min<rlim_t>(bytes, saved.rlim_max);
      if (::setrlimit(RLIMIT_FSIZE, &limited) != 0) throw std::runtime_error("setrlimit failed");
    }
    ~Limit() { ::setrlimit(RLIMIT_FSIZE, &saved); }
  };
  std::optional<StartedProcess> process;
  {
    const Limit limit(bytes);
    process.emplace(kRepmonExe, args);
  }
  return process->Wait();
}

std::string RepmonProgram() {
  return kRepmonExe;
}

ProcessResult RunRepmon(const std::vector<std::string>& args) {
  return RunProcess(kRepmonExe, args);
}

ScratchDir::ScratchDir(const std::string& name) {
  std::random_device seed_source;
  path_ =
      std::filesystem::temp_directory_path() /
      ("repmon_" + name + "_" + std::to_string(::getpid()) + "_" + std::to_string(seed_source()));
  std::filesystem::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

std::filesystem::path ScratchDir::Write(const std::string& name, const std::string& content) const {
  const auto file = path_ / name;
  std::ofstream(file, std::ios::binary) << content;
  return file;
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

int CountLines(const std::string& text) {
  int lines = 0;
  for (char c : text) lines += c == '\n';
  if (!text.empty() && text.back() != '\n') ++lines;
  return lines;
}

}  // namespace repmon::testing
