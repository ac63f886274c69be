#pragma once
// Files written whole or not at all: content goes to a fresh temporary beside the final name, created
// exclusively (O_CREAT | O_EXCL | O_NOFOLLOW: a planted file or symlink is never followed or overwritten), and
// is renamed onto the final name by commit(). The temporary is removed if the writer fails (destructor).
#include <string>

namespace vasotone {

class AtomicFile {
 public:
  // `what` prefixes messages ("--out", "table", "--waveform"). IoError naming the path if it cannot be created.
  AtomicFile(const std::string& final_path, const std::string& what);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();
  const std::string& temp_path() const { return temp_; }
  const std::string& final_path() const { return final_; }
  // Rename the temporary onto the final name (IoError with both paths on failure; the temporary is removed).
  void commit();

 private:
  std::string final_, temp_, what_;
  bool committed_ = false;
};

// IoError unless `dir` exists (it is created) and a file can be created in it: --out checked before computing.
void require_writable_directory(const std::string& dir, const std::string& what);

}  // namespace vasotone
