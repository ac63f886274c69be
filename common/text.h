#pragma once
// Text of numbers and durations, the one module (issue 28 item 6). Text is made with libfmt (fmt::format)
// everywhere; these are the shapes several places share, so they are written once:
//   exact(x)     17 significant digits ("%.17g"): round-trip text (canonical parameter texts, table coordinates,
//                spec values, checkpoint keys);
//   short_number 6 significant digits ("%g"): numbers in messages;
//   duration(s)  "42 s", "3 min 07 s", "1 h 05 min" (progress lines, ETAs, estimates); "?" when not finite.
#include <string>

#include <fmt/format.h>

namespace vasotone::text {

inline std::string exact(double x) { return fmt::format("{:.17g}", x); }
inline std::string short_number(double x) { return fmt::format("{:g}", x); }
std::string duration(double seconds);

}  // namespace vasotone::text
