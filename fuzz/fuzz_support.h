#pragma once
// What the three fuzz targets share: what counts as a bug, and a folder with nothing in it.
//
// Expected behaviour of a loader given arbitrary bytes: it returns a value, or it throws an exception
// derived from std::exception whose message says what is wrong (rheo::ScenarioError naming the field,
// std::invalid_argument for a bad shape parameter). A bug is everything else: a crash, a hang, an
// AddressSanitizer or UndefinedBehaviorSanitizer report, a leak, or an exception of another type (it
// would escape every catch (const std::exception&) in the application).
//
// RHEOSHAPE_FUZZ_STRICT=1 adds what the issue asks of the loaders beyond not crashing: a bad scenario or
// mesh is reported as a rheo::ScenarioError (the error that names the field, shown alike by
// `rheoshape-cli validate` and the open dialog), and whatever is accepted can be written and read back
// to the same document. Not the default: these are requirements on messages, not memory safety.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include <unistd.h>

namespace rheo::fuzz {

inline bool strictMode() {
  static const bool strict = [] {
    const char* value = std::getenv("RHEOSHAPE_FUZZ_STRICT");
    return value != nullptr && std::string(value) == "1";
  }();
  return strict;
}

/// Prints what went wrong and aborts, which libFuzzer records as a crash with the input that caused it.
[[noreturn]] inline void reportBug(const char* target, const std::string& what) {
  std::fprintf(stderr, "\n==== %s: BUG: %s\n", target, what.c_str());
  std::fflush(stderr);
  std::abort();
}

/// An empty folder, made once per process and removed at exit: relative file names in an input resolve
/// into it and find nothing, so a run does not depend on the folder it was started in.
inline const std::string& emptyBaseDir() {
  static std::string dir;
  if (dir.empty()) {
    char pattern[] = "/tmp/rheoshape-fuzz-XXXXXX";
    if (mkdtemp(pattern) == nullptr) {
      std::perror("mkdtemp");
      std::abort();
    }
    dir = pattern;
    std::atexit([] { rmdir(dir.c_str()); });
  }
  return dir;
}

}  // namespace rheo::fuzz
