// common/input_file.h
#include "common/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "common/errors.h"

namespace vasotone {

namespace {
struct FdCloser {
  int fd;
  ~FdCloser() { ::close(fd); }
};
InputError too_large(const std::string& path, const std::string& what, std::size_t max_bytes) {
  return InputError(what + " '" + path + "' has more than the " + std::to_string(max_bytes >> 20) +
                    " MiB such a file may have");
}
}  // namespace

void check_file_name(const std::string& path, const std::string& what) {
  if (path.find('\0') != std::string::npos)
    throw InputError(what + " '" + printable_message(path.substr(0, path.find('\0'))) +
                     "...': the file name contains a NUL byte");
}

std::string read_bounded_file(const std::string& path, const std::string& what, std::size_t max_bytes) {
  check_file_name(path, what);
  // Opened without blocking (a FIFO swapped in after a stat would block an ordinary open), then the opened
  // file itself is checked: only a regular file is read.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ENOENT || errno == ENOTDIR) throw InputError(what + " '" + path + "' does not exist");
    throw InputError("cannot read " + what + " '" + path + "': " + std::strerror(errno));
  }
  const FdCloser closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw InputError("cannot read " + what + " '" + path + "': " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw InputError(what + " '" + path + "' is not a regular file (a FIFO, device or directory is not read)");
  if (static_cast<unsigned long long>(st.st_size) > max_bytes) throw too_large(path, what, max_bytes);
  // Read to the end, never more than max_bytes + 1 (a file that grows while read, or /proc's size 0).
  std::string text(std::min<std::size_t>(static_cast<std::size_t>(st.st_size), max_bytes) + 1, '\0');
  std::size_t done = 0;
  for (;;) {
    if (done == text.size()) {
      if (text.size() > max_bytes) throw too_large(path, what, max_bytes);
      text.resize(std::min(max_bytes + 1, 2 * text.size()));
    }
    const ssize_t n = ::read(fd, &text[done], text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError("cannot read " + what + " '" + path + "': " + std::strerror(errno));
    if (n == 0) break;
    done += static_cast<std::size_t>(n);
  }
  text.resize(done);
  return text;
}

std::string sanitised_excerpt(const std::string& text, std::size_t max_chars) {
  std::string out;
  for (std::size_t i = 0; i < text.size() && out.size() < max_chars; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    out += c >= 0x20 && c < 0x7f ? static_cast<char>(c) : '?';
  }
  if (text.size() > out.size()) out += "...";
  return out;
}

namespace {
// The length of the well-formed UTF-8 sequence at text[i] (RFC 3629: no overlong forms, no surrogates, at most
// U+10FFFF), 0 if the bytes there are not one.
std::size_t utf8_length(const std::string& text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return k < text.size() ? static_cast<unsigned char>(text[k]) : 0u; };
  const unsigned c = byte(i);
  const auto cont = [&](std::size_t k, unsigned lo = 0x80, unsigned hi = 0xbf) {
    return byte(k) >= lo && byte(k) <= hi;
  };
  if (c < 0x80) return 1;
  if (c >= 0xc2 && c <= 0xdf) return cont(i + 1) ? 2 : 0;
  if (c >= 0xe0 && c <= 0xef) {
    const unsigned lo = c == 0xe0 ? 0xa0 : 0x80, hi = c == 0xed ? 0x9f : 0xbf;
    return cont(i + 1, lo, hi) && cont(i + 2) ? 3 : 0;
  }
  if (c >= 0xf0 && c <= 0xf4) {
    const unsigned lo = c == 0xf0 ? 0x90 : 0x80, hi = c == 0xf4 ? 0x8f : 0xbf;
    return cont(i + 1, lo, hi) && cont(i + 2) && cont(i + 3) ? 4 : 0;
  }
  return 0;
}
}  // namespace

std::string printable_message(const std::string& text, std::size_t max_bytes) {
  static const char* hex = "0123456789abcdef";
  const auto escape = [&](std::string& out, unsigned char c) {
    out += "\\x";
    out += hex[c >> 4];
    out += hex[c & 15];
  };
  std::string out;
  std::size_t i = 0;
  while (i < text.size() && out.size() < max_bytes) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    const std::size_t n = utf8_length(text, i);
    // Escaped: C0 controls and DEL, the C1 controls U+0080..U+009F (a terminal may take U+009B as CSI), and every
    // byte that is not part of well-formed UTF-8 (probe 2026-12-25, D12: 0xff was echoed raw).
    const bool c1 = n == 2 && c == 0xc2 && static_cast<unsigned char>(text[i + 1]) < 0xa0;
    if (n == 0 || c < 0x20 || c == 0x7f || c1) {
      for (std::size_t k = 0; k < std::max<std::size_t>(n, 1); ++k)
        escape(out, static_cast<unsigned char>(text[i + k]));
      i += std::max<std::size_t>(n, 1);
    } else {
      out.append(text, i, n);
      i += n;
    }
  }
  if (i < text.size()) out += "... (" + std::to_string(text.size() - i) + " more bytes)";
  return out;
}

void check_toml_depth(const std::string& text, const std::string& origin) {
  int line = 1, depth = 0, dots = 0;
  char quote = 0;
  bool comment = false, at_key = true;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      comment = false;
      quote = quote == '\'' || quote == '"' ? 0 : quote;  // single-line strings end (multi-line: approximate)
      dots = 0;
      at_key = depth == 0;
      continue;
    }
    if (comment) continue;
    if (quote) {
      if (c == '\\' && quote == '"') ++i;
      else if (c == quote) quote = 0;
      continue;
    }
    if (c == '"' || c == '\'') quote = c;
    else if (c == '#') comment = true;
    else if (c == '[' || c == '{') ++depth;
    else if (c == ']' || c == '}') depth = depth > 0 ? depth - 1 : 0;
    else if (c == '=') at_key = false;
    else if (c == '.' && at_key) ++dots;  // dotted keys and headers (not the numbers of values)
    if (depth + dots > kMaxTomlDepth)
      throw InputError(origin + ":" + std::to_string(line) + ": nested deeper than " + std::to_string(kMaxTomlDepth) +
                       " levels (tables, dotted keys, arrays)");
  }
}

std::string read_toml_file(const std::string& path, const std::string& what) {
  std::string text = read_bounded_file(path, what, kMaxTomlBytes);
  check_toml_depth(text, path);
  return text;
}

}  // namespace vasotone
