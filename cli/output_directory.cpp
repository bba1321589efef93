#include "cli/output_directory.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "cli/json_reader.h"
#include "cli/process_group.h"

namespace dribble {

namespace {

namespace fs = std::filesystem;

// "" when a file can be created in `dir`, else why not.
std::string WriteProblem(const std::string& dir) {
  const std::string probe = dir + "/.dribble-write-test-" + std::to_string(::getpid());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) return std::string("cannot create files in it (") + std::strerror(errno) + ")";
  ::close(fd);
  ::unlink(probe.c_str());
  return "";
}

// The folder itself when it exists, else the nearest ancestor that does
// (where the command will create it).
fs::path ExistingAncestor(const fs::path& dir) {
  fs::path p = fs::absolute(dir);
  std::error_code ec;
  while (!fs::exists(fs::symlink_status(p, ec)) && p.has_parent_path() && p != p.parent_path()) {
    p = p.parent_path();
  }
  return p;
}

std::string DirectoryProblem(const std::string& dir) {
  if (!IsValidUtf8(dir)) return "the path is not valid UTF-8 (results record it as JSON text)";
  std::error_code ec;
  const fs::path existing = ExistingAncestor(dir);
  if (!fs::is_directory(existing, ec)) {
    return existing == fs::absolute(dir)
               ? "exists and is not a folder"
               : "cannot be created: " + existing.string() + " is not a folder";
  }
  const std::string problem = WriteProblem(existing.string());
  if (problem.empty() || existing == fs::absolute(dir)) return problem;
  return "cannot be created in " + existing.string() + ": " + problem;
}

}  // namespace

bool CheckOutputDirectory(const std::string& option, const std::string& dir, std::ostream& err) {
  const std::string problem = DirectoryProblem(dir.empty() ? "." : dir);
  if (problem.empty()) return true;
  err << option << " " << ValidUtf8(dir) << ": " << problem << "\n";
  return false;
}

bool OutputDirectoryReady(const std::string& dir, const ProcessGroup& group, std::ostream& err) {
  bool ready = true;
  if (group.root() && !dir.empty()) ready = CheckOutputDirectory("--out", dir, err);
  if (group.size() > 1) ready = group.Broadcast(ready ? "1" : "0") == "1";
  return ready;
}

}  // namespace dribble
