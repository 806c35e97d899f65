#pragma once
// Shared by the libFuzzer targets (fuzz/*_fuzz.cpp, docs/hardening.md). Every
// loader takes a file name, so each input is written to one file per process,
// reused for every input: <scratch>/config/<subdir>/fuzz-input<ext>, where
// <scratch> is a mkdtemp directory in /tmp holding a copy of the shipped
// config/ tree. Relative references in the seeds (criteria/..., ../sticks/...)
// then resolve as they do in the real tree. The scratch copy is removed at exit.
//
// The contract every target checks: a loader either returns, or throws
// cybercue::InputError whose message is one non-empty line. Any other exception
// escapes to libFuzzer (reported as a crash, input saved); a multi-line or empty
// message aborts. Crashes, hangs and sanitizer reports are libFuzzer's own.
#include <cstddef>
#include <cstdint>
#include <string>

#include "cybercue/error.h"

namespace cybercue::fuzz {

// <scratch>/config (created on first use).
const std::string& ConfigCopy();

// Writes the input to <scratch>/config/<subdir>/fuzz-input<ext> and returns that path.
std::string WriteInput(const std::string& subdir, const std::string& ext, const uint8_t* data, size_t size);

// Aborts with the message when an InputError's message breaks the one-line rule.
void CheckMessage(const InputError& e);

// Writes the input, calls load(path), accepts success or a one-line InputError.
template <class Load>
int Run(const std::string& subdir, const std::string& ext, const uint8_t* data, size_t size, Load load) {
  const std::string path = WriteInput(subdir, ext, data, size);
  try {
    load(path);
  } catch (const InputError& e) {
    CheckMessage(e);
  }
  return 0;
}

}  // namespace cybercue::fuzz
