// common/input_file.h
#include "common/input_file.h"

#include <sys/stat.h>

#include <fstream>
#include <vector>

#include "common/errors.h"

namespace vasotone {

std::string read_bounded_file(const std::string& path, const std::string& what, std::size_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(what + " '" + path + "' does not exist");
  if (!S_ISREG(st.st_mode)) throw InputError(what + " '" + path + "' is not a regular file");
  if (static_cast<unsigned long long>(st.st_size) > max_bytes)
    throw InputError(what + " '" + path + "' has " + std::to_string(st.st_size) + " bytes, more than the " +
                     std::to_string(max_bytes >> 20) + " MiB an input file may have");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read " + what + " '" + path + "'");
  std::string text(max_bytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw InputError("cannot read " + what + " '" + path + "'");
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > max_bytes) throw InputError(what + " '" + path + "' grew beyond " + std::to_string(max_bytes >> 20) + " MiB");
  return text;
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

}  // namespace vasotone
