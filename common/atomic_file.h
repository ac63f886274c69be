#pragma once
// The one output layer: every file a command writes (results, tables, waveforms, checkpoints, JSON, CSV,
// plots' scripts, calibration and sensitivity outputs) goes through AtomicFile or write_file_atomically.
// - The final name must be missing or a regular file: a device, FIFO, socket, symlink or directory there is
//   refused (IoError), never replaced or written through (`--out /dev/null` as root used to replace the node).
// - Content goes to a fresh temporary NAME.partial.XXXXXXXXXXXX in the target folder, created exclusively
//   (O_CREAT | O_EXCL | O_NOFOLLOW: a planted file or symlink is never followed or overwritten).
// - Writes through write() are checked (a full disk is an IoError naming the final name); commit() fsyncs
//   the temporary, renames it onto the final name and fsyncs the folder. The temporary is removed if the
//   writer fails (destructor): nothing under the final name changes before the new content is whole.
// AppendFile adds records to an existing regular file of ours (checkpoints), never through a symlink.
// OutputDirectory is the lock of an output folder (`run`, `sensitivity`, `calibrate`): one per folder. Every
// AtomicFile into a folder that another process holds that way is refused (InputError naming the folder and the
// holder): it takes the folder's lock shared while it writes, so single files (`network --csv`, `--waveform`,
// tables) coexist with each other but never with a command that owns the folder.
#include <cstddef>
#include <string>

namespace vasotone {

class AtomicFile {
 public:
  // `what` prefixes messages ("--out", "table", "--waveform"). IoError naming the path if the final name is
  // not a regular file or the temporary cannot be created.
  AtomicFile(const std::string& final_path, const std::string& what);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();
  const std::string& temp_path() const { return temp_; }
  const std::string& final_path() const { return final_; }
  // Appends to the temporary through its descriptor, checked (IoError naming the final name: disk full).
  void write(const char* data, std::size_t size);
  void write(const std::string& text) { write(text.data(), text.size()); }
  // fsync, rename onto the final name (refused if something other than a regular file has appeared there),
  // fsync of the folder. IoError with both paths on failure; the temporary is removed.
  void commit();

 private:
  void open_temporary();
  std::string final_, temp_, what_;
  int fd_ = -1;
  int folder_lock_ = -1;  // DIR/.vasotone.lock held shared while the file is written (-1: none there, or ours)
  bool committed_ = false;
};

// A regular file opened for appending (O_APPEND | O_NOFOLLOW; IoError for a symlink, FIFO, device or a
// missing file); every append is checked (IoError naming the file: disk full) and flushed to the kernel.
class AppendFile {
 public:
  AppendFile() = default;
  AppendFile(const std::string& path, const std::string& what);
  AppendFile(AppendFile&& o) noexcept;
  AppendFile& operator=(AppendFile&& o) noexcept;
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;
  ~AppendFile();
  bool is_open() const { return fd_ >= 0; }
  void append(const std::string& text);
  void close();

 private:
  std::string path_, what_;
  int fd_ = -1;
};

// The whole of `content` under `path`, through an AtomicFile.
void write_file_atomically(const std::string& path, const std::string& what, const std::string& content);

// IoError unless `path` is missing or a regular file (lstat: a symlink is refused, not followed).
void require_regular_target(const std::string& path, const std::string& what);

// IoError unless `dir` exists (it is created) and a file can be created in it: --out checked before computing.
void require_writable_directory(const std::string& dir, const std::string& what);

// IoError unless a file can be created beside `path` and `path` itself may be replaced (a missing folder, a
// read-only folder, a device at the name): an output file checked before the work that produces it.
void require_writable_file(const std::string& path, const std::string& what);

// An output folder taken for one command: created, checked writable, and locked (DIR/.vasotone.lock, an
// flock the system releases however the process ends). A second vasotone into the same folder, whatever its
// command, is refused (InputError naming the folder and the holder's pid and command). Nothing in the folder
// is removed. The lock is held while the object lives.
class OutputDirectory {
 public:
  OutputDirectory(const std::string& dir, const std::string& command);
  OutputDirectory(const OutputDirectory&) = delete;
  OutputDirectory& operator=(const OutputDirectory&) = delete;
  ~OutputDirectory();
  const std::string& path() const { return dir_; }

 private:
  std::string dir_;
  int fd_ = -1;
};

}  // namespace vasotone
