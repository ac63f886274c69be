// common/atomic_file.h
#include "common/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>

#include "common/errors.h"

namespace vasotone {

namespace {
std::string random_suffix() {
  static std::mt19937_64 gen(std::random_device{}() ^ (static_cast<std::uint64_t>(::getpid()) << 32));
  char buf[24];
  std::snprintf(buf, sizeof buf, "%012llx", static_cast<unsigned long long>(gen() & 0xffffffffffffULL));
  return buf;
}
}  // namespace

AtomicFile::AtomicFile(const std::string& final_path, const std::string& what) : final_(final_path), what_(what) {
  for (int attempt = 0; attempt < 16; ++attempt) {
    const std::string t = final_ + ".partial." + random_suffix();
    const int fd = ::open(t.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd >= 0) {
      ::close(fd);
      temp_ = t;
      return;
    }
    if (errno != EEXIST)
      throw IoError(what_ + ": cannot create '" + t + "' (for '" + final_ + "'): " + std::strerror(errno));
  }
  throw IoError(what_ + ": cannot find a free temporary name beside '" + final_ + "'");
}

AtomicFile::~AtomicFile() {
  if (!committed_ && !temp_.empty()) std::remove(temp_.c_str());
}

void AtomicFile::commit() {
  struct stat st {};
  if (::lstat(final_.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw IoError(what_ + ": '" + final_ + "' is a directory");
  if (std::rename(temp_.c_str(), final_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    throw IoError(what_ + ": cannot rename '" + temp_ + "' to '" + final_ + "': " + why);
  }
  committed_ = true;
}

void require_writable_directory(const std::string& dir, const std::string& what) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError(what + ": cannot create directory '" + dir + "': " + ec.message());
  if (!std::filesystem::is_directory(dir, ec)) throw IoError(what + ": '" + dir + "' is not a directory");
  AtomicFile probe(dir + "/.vasotone-write-test", what);  // creates and removes a file: the real test
}

}  // namespace vasotone
