#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "client/render.h"

extern char** environ;

namespace kvp::client {
namespace {

bool executable(const std::string& path) { return access(path.c_str(), X_OK) == 0; }

// The program's path: itself when it names a path, else the first match on PATH.
std::optional<std::string> find_program(const std::string& program) {
  if (program.find('/') != std::string::npos) {
    return executable(program) ? std::optional(program) : std::nullopt;
  }
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::string candidate = dir + "/" + program;
    if (executable(candidate)) return candidate;
  }
  return std::nullopt;
}

// A temporary file removed when this goes out of scope.
struct TempFile {
  std::string path;
  int fd = -1;
  explicit TempFile(const char* suffix) {
    const char* tmp = std::getenv("TMPDIR");
    std::string templ = fmt::format("{}/kvp-XXXXXX{}", tmp && *tmp ? tmp : "/tmp", suffix);
    fd = mkstemps(templ.data(), static_cast<int>(std::string_view(suffix).size()));
    if (fd >= 0) path = templ;
  }
  ~TempFile() {
    if (fd >= 0) close(fd);
    if (!path.empty()) unlink(path.c_str());
  }
  std::string read() const {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
};

}  // namespace

Result<std::string> render_svg(const msg::Plan& plan, const std::string& dot_program) {
  return render_svg(plan, nullptr, dot_program);
}

Result<std::string> render_svg(const msg::Plan& plan, const msg::ExecutionStatus* status,
                               const std::string& dot_program) {
  const auto program = find_program(dot_program);
  if (!program) {
    return fail(ErrorCode::kTool,
                fmt::format("Graphviz '{}' was not found: SVG needs Graphviz (Debian: apt-get "
                            "install graphviz); --format dot writes the graph without it",
                            dot_program));
  }
  TempFile input(".dot"), output(".svg"), errors(".txt");
  if (input.fd < 0 || output.fd < 0 || errors.fd < 0) {
    return fail(ErrorCode::kIo, "cannot create temporary files for Graphviz");
  }
  const std::string dot = render_dot(plan, status);
  if (write(input.fd, dot.data(), dot.size()) != static_cast<ssize_t>(dot.size())) {
    return fail(ErrorCode::kIo, "cannot write the DOT text for Graphviz");
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, output.fd, 1);
  posix_spawn_file_actions_adddup2(&actions, errors.fd, 2);
  std::vector<std::string> args = {*program, "-Tsvg", input.path};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, program->c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    return fail(ErrorCode::kTool, fmt::format("cannot run {}: {}", *program, std::strerror(rc)));
  }
  int exit_status = 0;
  while (waitpid(pid, &exit_status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(exit_status) || WEXITSTATUS(exit_status) != 0) {
    return fail(ErrorCode::kTool, fmt::format("{} -Tsvg failed: {}", *program, errors.read()));
  }
  return output.read();
}

}  // namespace kvp::client
