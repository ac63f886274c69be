#pragma once
// The one bounded reader of input files (configs, scenarios, grids, calibration and sensitivity specs,
// calibration data CSVs, inflow waveform CSVs, checkpoints): a regular file only (the opened file is checked:
// a FIFO, device or directory is refused at once, so nothing blocks or grows without end), of at most
// max_bytes (never more is read, whatever the file's size says). TOML text is checked for its nesting before
// any TOML parser sees it. Messages name the file and line; file content appears only as a short sanitised
// excerpt.
#include <cstddef>
#include <string>

namespace vasotone {

inline constexpr std::size_t kMaxTomlBytes = 4u << 20;        // config, scenario, grid and spec files
inline constexpr std::size_t kMaxCsvBytes = 64u << 20;        // inflow waveforms, calibration data
inline constexpr std::size_t kMaxCheckpointBytes = 1u << 30;  // sensitivity checkpoints (2^26 runs x outputs)
inline constexpr int kMaxTomlDepth = 32;                      // nesting of tables, arrays and inline tables

// InputError "`what`: the file name contains a NUL byte" if it does: the system calls would read the name up to it,
// another file (probe 2026-12-25, D10: a config's "p.json\u0000junk", a Python string with "\0").
void check_file_name(const std::string& path, const std::string& what);
// The whole file; InputError "`what` 'path': ..." if missing, not a regular file, larger than max_bytes, or
// unreadable.
std::string read_bounded_file(const std::string& path, const std::string& what, std::size_t max_bytes);
// InputError naming `origin` and the line if the TOML text nests deeper than kMaxTomlDepth (dotted keys and
// headers, arrays, inline tables): checked before the TOML parser sees it (it recurses per level).
void check_toml_depth(const std::string& text, const std::string& origin);
// read_bounded_file (kMaxTomlBytes) and check_toml_depth: the text of a TOML input, ready for the parser.
std::string read_toml_file(const std::string& path, const std::string& what);
// At most max_chars of `text`, every byte outside printable ASCII as '?', "..." if cut: what a message may
// show of an input's content.
std::string sanitised_excerpt(const std::string& text, std::size_t max_chars = 40);
// A message as one printable line for a terminal (main's error line): control characters (newlines, ESC, C1
// controls, ...) and bytes that are not well-formed UTF-8 as \xNN, UTF-8 kept, cut at max_bytes (on a character
// boundary) with the count of what was left out; a name or value of the user's that reached a message can neither span
// lines, drive the terminal nor fill the screen.
std::string printable_message(const std::string& text, std::size_t max_bytes = 2000);

}  // namespace vasotone
