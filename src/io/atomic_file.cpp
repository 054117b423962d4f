#include "io/atomic_file.h"

#include <fcntl.h>
#include <fmt/core.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>

namespace fs = std::filesystem;

namespace tray {

std::string temp_path_for(const std::string& path) {
  fs::path p(path);
  return (p.parent_path() / fmt::format(".{}.tmp{}", p.filename().string(), ::getpid())).string();
}

void discard_file(const std::string& tmp) {
  std::error_code ec;
  fs::remove(tmp, ec);
}

void commit_file(const std::string& tmp, const std::string& path) {
  int fd = ::open(tmp.c_str(), O_RDONLY);
  bool synced = fd >= 0 && ::fsync(fd) == 0;
  if (fd >= 0) ::close(fd);
  if (!synced) {
    discard_file(tmp);
    throw std::runtime_error(fmt::format("{}: cannot write: flushing to the disk failed", path));
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    discard_file(tmp);
    throw std::runtime_error(fmt::format("{}: cannot write: {}", path, ec.message()));
  }
}

}  // namespace tray
