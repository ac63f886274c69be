#include "common/text.h"

#include <cmath>

namespace vasotone::text {

std::string duration(double s) {
  if (!std::isfinite(s)) return "?";
  if (s < 60) return fmt::format("{:.0f} s", s);
  if (s < 3600) return fmt::format("{} min {:02d} s", static_cast<int>(s / 60), static_cast<int>(std::fmod(s, 60)));
  return fmt::format("{} h {:02d} min", static_cast<int>(s / 3600), static_cast<int>(std::fmod(s, 3600) / 60));
}

}  // namespace vasotone::text
