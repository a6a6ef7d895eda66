#pragma once
// Shared by the scenario and mesh readers: their messages, and reading a file with a size limit.
#include "core/scenario.h"  // ScenarioError

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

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

// Generic names, so in a namespace of their own: the readers bring them in with using-declarations.
namespace json_text {

/// A user's string, quoted and escaped to ASCII, cut short so a pasted novel cannot flood a message.
inline std::string quoteText(const std::string& text) {
  using Json = nlohmann::ordered_json;
  constexpr std::size_t kMax = 60;
  const bool cut = text.size() > kMax;
  // Cutting may split a UTF-8 sequence: the replace handler turns a partial one into U+FFFD.
  return Json(cut ? text.substr(0, kMax) : text).dump(-1, ' ', true, Json::error_handler_t::replace) +
         (cut ? "..." : "");
}

/// A key as a message names it: as written, or quoted and escaped when it holds a control character (a
/// NUL would end the message where it is printed).
inline std::string keyName(std::string_view key) {
  const bool plain = std::none_of(key.begin(), key.end(),
                                  [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; });
  return plain ? std::string(key) : quoteText(std::string(key));
}

/// What a JSON value is, for "expected X, got Y". Containers are never dumped: they may be huge or deep.
inline std::string describe(const nlohmann::ordered_json& v) {
  using Json = nlohmann::ordered_json;
  switch (v.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::boolean: return v.get<bool>() ? "true" : "false";
    case Json::value_t::string: return "the string " + quoteText(v.get<std::string>());
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float: return v.dump();
    case Json::value_t::array:
      return "an array of " + std::to_string(v.size()) + (v.size() == 1 ? " value" : " values");
    case Json::value_t::object: return "an object";
    default: return "a value of type " + std::string(v.type_name());
  }
}

/// Refuses the document: path names the field ("arms[2].base"), message says what is wrong.
[[noreturn]] inline void fail(const std::string& path, const std::string& message) {
  throw ScenarioError(path, message);
}

/// The path of an array's element: "nodes[3]".
inline std::string element(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

/// The file's text, read with a size limit (bytes): at most `limit` + 1 bytes are read, so a huge file or
/// an endless device is refused without reading it all. `what` names the kind of file in messages
/// ("mesh"). Refusals name the field "file".
inline std::string readFileLimited(const std::string& path, std::size_t limit, const std::string& what) {
  std::error_code ec;
  const auto type = std::filesystem::status(path, ec).type();
  if (type == std::filesystem::file_type::directory)
    fail("file", path + " is a folder, not a " + what + " file");
  // A pipe or a device would block or never end: only a plain file (or a link to one) is read.
  if (!ec && type != std::filesystem::file_type::regular && type != std::filesystem::file_type::not_found)
    fail("file", path + " is not a plain file (a pipe, a device or a socket), not a " + what + " file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("file", "cannot open " + path + ": " + std::strerror(errno));
  std::string text;
  std::vector<char> buffer(1 << 16);
  while (in && text.size() <= limit) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    text.append(buffer.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (text.size() > limit)
    fail("file", path + " is too large (a " + what + " file may have at most " + std::to_string(limit >> 20) +
                     " MiB)");
  if (in.bad()) fail("file", "cannot read " + path + ": " + std::strerror(errno));
  if (text.empty()) fail("file", path + " is empty");
  return text;
}

}  // namespace json_text

}  // namespace rheo
