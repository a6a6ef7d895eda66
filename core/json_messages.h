#pragma once
// Shared by the scenario and mesh readers.
#include <string>

namespace rheo {

// nlohmann's messages start with "[json.exception.parse_error.101] " and quote what was last read,
// raw: keep the useful part and make it printable ASCII.
inline std::string cleanJsonParserMessage(const char* what) {
  std::string text = what;
  if (const auto end = text.find("] "); text.rfind("[json.exception.", 0) == 0 && end != std::string::npos)
    text.erase(0, end + 2);
  for (char& c : text)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7F) c = '?';
  return text;
}

}  // namespace rheo
