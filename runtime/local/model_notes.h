#pragma once
// The notes a composed local model gives the user (runtime/local/composite_local_model.h): one line per distinct
// kind (a fallback reason, a hand-over, a mapping between models), said once per model object, to
// LocalModelOptions::notify (stderr when empty). Shared by the parts of one model, so each kind is said once
// whichever part meets it.
#include <functional>
#include <iostream>
#include <set>
#include <string>
#include <utility>

#include "common/text.h"

namespace vasotone {

class ModelNotes {
 public:
  explicit ModelNotes(std::function<void(const std::string&)> notify) : notify_(std::move(notify)) {}
  // Says `text` unless a note of this kind was said before.
  void say(const std::string& kind, const std::string& text) {
    if (!said_.insert(kind).second) return;
    if (notify_)
      notify_(text);
    else
      std::cerr << "vasotone: note: " << text << "\n";
  }

 private:
  std::function<void(const std::string&)> notify_;
  std::set<std::string> said_;
};

// A number as the notes print it ("%.6g", common/text.h).
inline std::string note_number(double x) { return text::short_number(x); }

}  // namespace vasotone
