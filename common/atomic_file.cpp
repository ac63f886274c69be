// common/atomic_file.h
#include "common/input_file.h"
#include "common/atomic_file.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <random>
#include <set>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "common/errors.h"

namespace vasotone {

namespace {

std::string random_suffix() {
  static std::mt19937_64 gen(std::random_device{}() ^ (static_cast<std::uint64_t>(::getpid()) << 32));
  return fmt::format("{:012x}", gen() & 0xffffffffffffULL);
}

const char* kind_of(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISLNK(m)) return "a symbolic link";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISSOCK(m)) return "a socket";
  if (S_ISCHR(m) || S_ISBLK(m)) return "a device";
  return "not a regular file";
}

std::string folder_of(const std::string& path) {
  const std::string parent = std::filesystem::path(path).parent_path().string();
  return parent.empty() ? "." : parent;
}

// Makes the rename durable (best effort: a folder that cannot be opened read-only is left as it is).
void sync_folder(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

// The folders this process holds through an OutputDirectory (canonical paths): its own files go in freely.
std::mutex g_held_mutex;
std::multiset<std::string>& held_folders() {
  static std::multiset<std::string> held;
  return held;
}

// The one spelling of a folder: absolute, symlinks resolved, no "." / ".." and no trailing separator
// ("out/x/", "./out/x" and "out/y/../x" are one folder).
std::string canonical_folder(const std::string& dir) {
  std::error_code ec;
  std::string c = std::filesystem::weakly_canonical(dir, ec).string();
  if (ec) c = dir;
  while (c.size() > 1 && c.back() == '/') c.pop_back();
  return c;
}

bool held_by_this_process(const std::string& dir) {
  const std::lock_guard<std::mutex> lock(g_held_mutex);
  return held_folders().count(canonical_folder(dir)) > 0;
}

// The holder's "pid N, vasotone COMMAND" line of a lock file, printable.
std::string lock_holder(int fd) {
  char holder[96] = {0};
  const ssize_t n = ::pread(fd, holder, sizeof holder - 1, 0);
  std::string who(holder, n > 0 ? static_cast<std::size_t>(n) : 0);
  for (char& c : who)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = ' ';
  while (!who.empty() && who.back() == ' ') who.pop_back();
  return who;
}

// The shared lock of `dir`'s .vasotone.lock while one file is written into it: -1 when there is no lock file
// (no folder command has used the folder) or the folder is this process's own; InputError when another process
// holds the folder. The lock file is never created here (a single file leaves no lock file behind).
int share_folder_lock(const std::string& dir, const std::string& what) {
  if (held_by_this_process(dir)) return -1;
  const std::string lock = dir + "/.vasotone.lock";
  const int fd = ::open(lock.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return -1;
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return -1;
  }
  if (::flock(fd, LOCK_SH | LOCK_NB) != 0) {
    const std::string who = lock_holder(fd);
    ::close(fd);
    throw InputError(what + ": the folder '" + dir + "' is in use by another vasotone" +
                     (who.empty() ? "" : " (" + who + ")") + ": wait for it or write elsewhere");
  }
  return fd;
}

}  // namespace

void require_regular_target(const std::string& path, const std::string& what) {
  check_file_name(path, what);
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return;  // missing (or unreachable: creating the temporary will say why)
  if (!S_ISREG(st.st_mode))
    throw IoError(what + ": '" + path + "' is " + kind_of(st.st_mode) +
                  ", not a regular file: it is never replaced or written through (give another path)");
}

AtomicFile::AtomicFile(const std::string& final_path, const std::string& what) : final_(final_path), what_(what) {
  require_regular_target(final_, what_);
  folder_lock_ = share_folder_lock(folder_of(final_), what_);
  try {
    open_temporary();
  } catch (...) {
    if (folder_lock_ >= 0) ::close(folder_lock_);
    throw;
  }
}

void AtomicFile::open_temporary() {
  for (int attempt = 0; attempt < 16; ++attempt) {
    const std::string t = final_ + ".partial." + random_suffix();
    fd_ = ::open(t.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd_ >= 0) {
      temp_ = t;
      return;
    }
    if (errno != EEXIST)
      throw IoError(what_ + ": cannot create '" + t + "' (for '" + final_ + "'): " + std::strerror(errno));
  }
  throw IoError(what_ + ": cannot find a free temporary name beside '" + final_ + "'");
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_ && !temp_.empty()) std::remove(temp_.c_str());
  if (folder_lock_ >= 0) ::close(folder_lock_);
}

void AtomicFile::write(const char* data, std::size_t size) {
  if (fd_ < 0) throw InternalError("AtomicFile::write after commit: " + final_);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd_, data + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw IoError(what_ + ": writing '" + final_ + "' failed after " + std::to_string(done) + " of " +
                    std::to_string(size) + " bytes: " + (n < 0 ? std::strerror(errno) : "no progress") +
                    " (disk full?)");
    done += static_cast<std::size_t>(n);
  }
}

void AtomicFile::commit() {
  if (fd_ >= 0) {  // whoever wrote the temporary (this object, HDF5 image, a stream): fsync covers the file
    if (::fsync(fd_) != 0 && errno != EINVAL)
      throw IoError(what_ + ": writing '" + final_ + "' failed at fsync: " + std::strerror(errno));
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) throw IoError(what_ + ": writing '" + final_ + "' failed at close: " + std::strerror(errno));
  }
  require_regular_target(final_, what_);  // again: something may have been planted while we wrote
  if (std::rename(temp_.c_str(), final_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    throw IoError(what_ + ": cannot rename '" + temp_ + "' to '" + final_ + "': " + why);
  }
  committed_ = true;
  sync_folder(folder_of(final_));
}

void write_file_atomically(const std::string& path, const std::string& what, const std::string& content) {
  AtomicFile f(path, what);
  f.write(content);
  f.commit();
}

AppendFile::AppendFile(const std::string& path, const std::string& what) : path_(path), what_(what) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw IoError(what + ": cannot open '" + path + "' for appending: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    close();
    throw IoError(what + ": '" + path + "' is not a regular file");
  }
}

AppendFile::AppendFile(AppendFile&& o) noexcept : path_(std::move(o.path_)), what_(std::move(o.what_)), fd_(o.fd_) {
  o.fd_ = -1;
}

AppendFile& AppendFile::operator=(AppendFile&& o) noexcept {
  if (this != &o) {
    close();
    path_ = std::move(o.path_);
    what_ = std::move(o.what_);
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

AppendFile::~AppendFile() { close(); }

void AppendFile::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void AppendFile::append(const std::string& text) {
  if (fd_ < 0) throw InternalError("AppendFile::append on a closed file: " + path_);
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw IoError(what_ + ": writing '" + path_ + "' failed: " + (n < 0 ? std::strerror(errno) : "no progress") +
                    " (disk full?)");
    done += static_cast<std::size_t>(n);
  }
}

void require_writable_directory(const std::string& dir, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec))
    throw IoError(what + ": '" + dir + "' is not a directory");
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError(what + ": cannot create directory '" + dir + "': " + ec.message());
  if (!std::filesystem::is_directory(dir, ec)) throw IoError(what + ": '" + dir + "' is not a directory");
  AtomicFile probe(dir + "/.vasotone-write-test", what);  // creates and removes a file: the real test
}

void require_writable_file(const std::string& path, const std::string& what) {
  check_file_name(path, what);
  const std::string dir = folder_of(path);
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw IoError(what + ": the folder '" + dir + "' does not exist");
  AtomicFile probe(path, what);  // the final name checked, a temporary created beside it and removed
}

OutputDirectory::OutputDirectory(const std::string& dir, const std::string& command) : dir_(dir) {
  require_writable_directory(dir, "--out");
  const std::string lock = dir + "/.vasotone.lock";
  fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0644);
  if (fd_ < 0) throw IoError("--out: cannot create the lock file '" + lock + "': " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    throw IoError("--out: the lock file '" + lock + "' is not a regular file");
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const std::string who = lock_holder(fd_);
    ::close(fd_);
    fd_ = -1;
    throw InputError("--out: '" + dir + "' is in use by another vasotone" + (who.empty() ? "" : " (" + who + ")") +
                     ": wait for it or give another --out");
  }
  const std::string me = "pid " + std::to_string(::getpid()) + ", vasotone " + command;
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, me.data(), me.size(), 0) < 0) {
    // the holder's name is only informative
  }
  const std::lock_guard<std::mutex> guard(g_held_mutex);
  held_folders().insert(canonical_folder(dir_));
}

OutputDirectory::~OutputDirectory() {
  if (fd_ < 0) return;
  {
    const std::lock_guard<std::mutex> lock(g_held_mutex);
    auto& held = held_folders();
    const auto it = held.find(canonical_folder(dir_));
    if (it != held.end()) held.erase(it);
  }
  ::close(fd_);  // releases the flock; the file stays (removing it would race another command)
}

JoinedOutputDirectory::JoinedOutputDirectory(const std::string& dir) {
  const std::lock_guard<std::mutex> guard(g_held_mutex);  // registered first: the probe below is then ours
  key_ = canonical_folder(dir);
  held_folders().insert(key_);
}

JoinedOutputDirectory::~JoinedOutputDirectory() {
  const std::lock_guard<std::mutex> guard(g_held_mutex);
  auto& held = held_folders();
  const auto it = held.find(key_);
  if (it != held.end()) held.erase(it);
}

}  // namespace vasotone
