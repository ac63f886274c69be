// common/h5_image.h
#include "common/h5_image.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "common/errors.h"

namespace vasotone {

h5::Handle in_memory_fapl() {
  h5::Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (!fapl.ok() || H5Pset_fapl_core(fapl.get(), 1 << 20, 0) < 0 ||
      H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG) < 0)
    throw IoError("HDF5: cannot set up an in-memory file");
  return fapl;
}

void save_h5_image(const h5::File& file, const std::string& path, const std::string& shown) {
  if (H5Fflush(file.id(), H5F_SCOPE_GLOBAL) < 0) throw IoError("'" + shown + "': HDF5 flush failed (out of memory?)");
  const ssize_t size = H5Fget_file_image(file.id(), nullptr, 0);
  if (size <= 0) throw IoError("'" + shown + "': cannot take the HDF5 file image");
  std::vector<char> image(static_cast<std::size_t>(size));
  if (H5Fget_file_image(file.id(), image.data(), image.size()) != size)
    throw IoError("'" + shown + "': cannot take the HDF5 file image");
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError("cannot write '" + shown + "' (" + path + "): " + std::strerror(errno));
  std::size_t done = 0;
  while (done < image.size()) {
    const ssize_t n = ::write(fd, image.data() + done, image.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = n < 0 ? std::strerror(errno) : "no progress";
      ::close(fd);
      throw IoError("writing '" + shown + "' failed after " + std::to_string(done) + " of " +
                    std::to_string(image.size()) + " bytes: " + why);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 && errno != EINVAL) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    throw IoError("writing '" + shown + "' failed at fsync: " + why);
  }
  if (::close(fd) != 0) throw IoError("writing '" + shown + "' failed at close: " + std::strerror(errno));
}

}  // namespace vasotone
