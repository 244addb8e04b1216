#include "penumbra/files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <set>

namespace penumbra {

namespace {

// The temporary file of `path`, written and closed; throws Output_error (after removing it).
std::string write_temporary(const std::string& path, const std::string& contents) {
  if (path.empty()) throw Output_error("an output file name is empty");
  if (path.find('\0') != std::string::npos) throw Output_error("an output file name contains a NUL byte");
  const std::filesystem::path target(path);
  std::filesystem::path dir = target.parent_path();
  if (dir.empty()) dir = ".";
  std::string tmpl = (dir / (".tmp." + target.filename().string() + ".XXXXXX")).string();
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  const int fd = mkstemp(buf.data());
  if (fd < 0) throw Output_error(path + ": cannot create a temporary file in '" + dir.string() + "'");
  const std::string tmp(buf.data());
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  std::size_t done = 0;
  while (done < contents.size()) {
    const ssize_t w = ::write(fd, contents.data() + done, contents.size() - done);
    if (w <= 0) {
      ::close(fd);
      std::remove(tmp.c_str());
      throw Output_error(path + ": write failed");
    }
    done += static_cast<std::size_t>(w);
  }
  if (::close(fd) != 0) {
    std::remove(tmp.c_str());
    throw Output_error(path + ": cannot write the file");
  }
  return tmp;
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& contents) {
  write_files_atomically({{path, contents}});
}

void write_files_atomically(const std::vector<std::pair<std::string, std::string>>& files) {
  std::set<std::string> seen;
  for (const auto& f : files) {
    std::error_code ec;
    const std::string key = std::filesystem::absolute(f.first, ec).lexically_normal().string();
    if (!seen.insert(ec ? f.first : key).second) throw Output_error(f.first + ": named for two outputs of one command");
  }
  std::vector<std::string> tmps;
  try {
    for (const auto& [path, contents] : files) tmps.push_back(write_temporary(path, contents));
  } catch (...) {
    for (const std::string& t : tmps) std::remove(t.c_str());
    throw;
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (std::rename(tmps[i].c_str(), files[i].first.c_str()) == 0) continue;
    // All or nothing: undo the renames already done, drop the other temporaries.
    for (std::size_t k = 0; k < i; ++k) std::remove(files[k].first.c_str());
    for (std::size_t k = i; k < files.size(); ++k) std::remove(tmps[k].c_str());
    throw Output_error(files[i].first + ": cannot write the file");
  }
}

}  // namespace penumbra
