#pragma once
// Shared by the fuzz targets: the libFuzzer entry point and a scratch file for loaders that
// take a path (the programs read their YAML through config::Document::load, which also
// rejects directories and NUL bytes: the fuzzers go through that same door).

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace shipauto::fuzz {

// A private directory for this process, removed at exit (not after a crash: then the last
// input is left for inspection beside libFuzzer's own crash file).
class ScratchDir {
 public:
  ScratchDir() {
    std::error_code ec;
    // tmpfs when there is one: a disk-backed /tmp costs a third of the executions per second.
    std::filesystem::path base = "/dev/shm";
    if (::access(base.c_str(), W_OK) != 0) base = std::filesystem::temp_directory_path(ec);
    if (ec) base = "/tmp";
    path_ = base / ("shipauto-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(path_, ec);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// Writes the input to <scratch>/<name> (the same file every call) and returns its path.
inline std::string write_input(const std::uint8_t* data, std::size_t size, const std::string& name) {
  static const ScratchDir dir;
  const std::string path = (dir.path() / name).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) __builtin_trap();  // the scratch file itself failed: not a finding, but never silent
  return path;
}

}  // namespace shipauto::fuzz
