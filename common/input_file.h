#pragma once
// Bounded reading of input files (config and grid TOML, inflow CSV): a regular file (a FIFO, device or
// directory is refused before it is opened, so nothing blocks or grows without end) of at most max_bytes.
#include <cstddef>
#include <string>

namespace vasotone {

inline constexpr std::size_t kMaxTomlBytes = 4u << 20;   // config, scenario and grid files
inline constexpr std::size_t kMaxCsvBytes = 64u << 20;   // inflow waveforms
inline constexpr int kMaxTomlDepth = 32;                 // nesting of tables, arrays and inline tables

// The whole file; InputError "`what` 'path': ..." if missing, not a regular file, larger than max_bytes, or
// unreadable.
std::string read_bounded_file(const std::string& path, const std::string& what, std::size_t max_bytes);
// InputError naming `origin` and the line if the TOML text nests deeper than kMaxTomlDepth (dotted keys and
// headers, arrays, inline tables): checked before the TOML parser sees it (it recurses per level).
void check_toml_depth(const std::string& text, const std::string& origin);

}  // namespace vasotone
