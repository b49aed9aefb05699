#include "write_error.hpp"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

namespace fsiv {

std::string errno_text(int err) {
  std::string s = std::strerror(err);
  if (!s.empty()) s[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(s[0])));
  return s;
}

void write_file(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".partial";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) throw WriteError(tmp, errno_text(errno));
  int err = 0;
  if (std::fwrite(text.data(), 1, text.size(), f) != text.size() || std::fflush(f) != 0) err = errno;
  if (std::fclose(f) != 0 && err == 0) err = errno;
  if (err == 0 && std::rename(tmp.c_str(), path.c_str()) != 0) err = errno;
  if (err != 0) {
    std::remove(tmp.c_str());
    throw WriteError(path, errno_text(err));
  }
}

void reserve_space(const std::string& path, long long bytes) {
  if (bytes <= 0) return;
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) throw WriteError(path, errno_text(errno));
  struct stat st {};
  int err = ::fstat(fd, &st) == 0 ? 0 : errno;
  const std::string need = " (" + std::to_string(bytes / 1024) + " KB were needed for the next write)";
  struct rlimit limit {};
  if (err == 0 && ::getrlimit(RLIMIT_FSIZE, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY &&
      static_cast<unsigned long long>(st.st_size) + static_cast<unsigned long long>(bytes) > limit.rlim_cur) {
    ::close(fd);
    throw WriteError(path, "file too large: the file-size limit (ulimit -f) is " + std::to_string(limit.rlim_cur / 1024) +
                               " KB" + need);
  }
  if (err == 0 && ::fallocate(fd, FALLOC_FL_KEEP_SIZE, st.st_size, bytes) != 0) err = errno;
  if (err == EOPNOTSUPP || err == ENOSYS) {  // no reservation here: at least the free space
    struct statvfs fs {};
    err = ::fstatvfs(fd, &fs) == 0 && static_cast<unsigned long long>(fs.f_bavail) * fs.f_frsize <
                                          static_cast<unsigned long long>(bytes)
              ? ENOSPC
              : 0;
  }
  ::close(fd);
  if (err != 0) throw WriteError(path, errno_text(err) + need);
}

void release_reserve(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) (void)::truncate(path.c_str(), st.st_size);
}

}  // namespace fsiv
