#include "common/choices.h"

#include "common/errors.h"

namespace vasotone {

void throw_choice_error(const std::string& where, const std::vector<std::string>& names, const std::string& got) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + ("\"" + n + "\"");
  throw InputError(where + ": must be one of " + list + ", got \"" + got + "\"");
}

Pathology parse_pathology(const std::string& name) {
  if (auto p = parse_choice<Pathology>(name)) return *p;
  throw InputError("pathology must be \"healthy\" or \"calcified\", got \"" + name + "\"");
}

}  // namespace vasotone
