#include "ui/keys.h"

#include <cctype>
#include <string>

namespace pushtamp::ui::keys {

int KeyFromName(const char* name, bool* ctrl) {
  std::string s(name);
  for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  *ctrl = false;
  if (s.rfind("ctrl+", 0) == 0) {
    *ctrl = true;
    s = s.substr(5);
  }
  if (s.size() == 1 && s[0] >= 'a' && s[0] <= 'z') return 'A' + (s[0] - 'a');
  if (s == "space") return kSpace;
  if (s == "left") return kLeft;
  if (s == "right") return kRight;
  if (s == "up") return kUp;
  if (s == "down") return kDown;
  if (s == "escape") return kEscape;
  if (s == "enter") return kEnter;
  if (s == "tab") return kTab;
  if (s == "backspace") return kBackspace;
  if (s == "delete") return kDelete;
  if (s == "home") return kHome;
  if (s == "end") return kEnd;
  return -1;
}

}  // namespace pushtamp::ui::keys
