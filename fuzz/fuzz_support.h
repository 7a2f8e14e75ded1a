// What every fuzz target shares: the abort that libFuzzer reports as a crash, this process' own
// work folder where the input is written as a file (the loaders read files, and name them in their
// messages), and the rule all loaders keep: bad input is rejected with an InputError that names the
// file, never with anything else.
#pragma once

#include <stdlib.h>

#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "model/io/errors.h"

namespace yawlab::fuzz {

[[noreturn]] inline void Die(const std::string& message) {
  std::fprintf(stderr, "yawlab fuzz target: %s\n", message.c_str());
  std::abort();
}

// A fresh folder for this process, made on first use and removed at exit.
inline const std::string& WorkDir() {
  // Never freed: the exit handler still needs it.
  static const std::string* const dir = [] {
    std::string pattern = (std::filesystem::temp_directory_path() / "yawlab-fuzz-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) Die("cannot create a temporary folder");
    const std::string* made = new std::string(pattern);
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(WorkDir(), ignored);
    });
    return made;
  }();
  return *dir;
}

inline void WriteFile(const std::string& path, const void* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) Die("cannot write " + path);
}

// Runs `load_and_check` on the input file `path`: an InputError naming `path` is the expected
// answer to bad input; an InputError that does not name it, or any other exception, aborts.
template <class F>
void ExpectOnlyInputErrors(const std::string& path, F&& load_and_check) {
  try {
    load_and_check();
  } catch (const InputError& e) {
    if (std::string(e.what()).find(path) == std::string::npos) {
      Die(std::string("an InputError that does not name the file: ") + e.what());
    }
  } catch (const std::exception& e) {
    Die(std::string("not an InputError: ") + e.what());
  }
}

}  // namespace yawlab::fuzz
