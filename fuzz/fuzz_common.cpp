#include "fuzz_common.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string_view>

namespace cybercue::fuzz {
namespace {

namespace fs = std::filesystem;

struct Scratch {
  fs::path root;
  fs::path config;
  Scratch() {
    char tmpl[] = "/tmp/cybercue-fuzz-XXXXXX";
    if (!mkdtemp(tmpl)) {
      std::perror("mkdtemp");
      std::abort();
    }
    root = tmpl;
    config = root / "config";
    fs::copy(CYBERCUE_SOURCE_CONFIG_DIR, config, fs::copy_options::recursive);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(root, ec);
  }
};

Scratch& TheScratch() {
  static Scratch s;
  return s;
}

}  // namespace

const std::string& ConfigCopy() {
  static const std::string c = TheScratch().config.string();
  return c;
}

std::string WriteInput(const std::string& subdir, const std::string& ext, const uint8_t* data, size_t size) {
  const fs::path dir = subdir.empty() ? fs::path(ConfigCopy()) : fs::path(ConfigCopy()) / subdir;
  const std::string path = (dir / ("fuzz-input" + ext)).string();
  static std::string made;  // a folder the shipped tree lacks (sessions/), made once
  if (made != dir.string()) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    made = dir.string();
  }
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  f.close();
  if (!f) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

void CheckMessage(const InputError& e) {
  const std::string_view m = e.what();
  if (m.empty() || m.find('\n') != std::string_view::npos || m.find('\r') != std::string_view::npos) {
    std::fprintf(stderr, "fuzz: InputError message is not one non-empty line: [%s]\n", e.what());
    std::abort();
  }
}

}  // namespace cybercue::fuzz
