// Shared helpers of the fuzz targets (tests/fuzz/*_fuzz.cpp): the input as a
// string, a per-process temporary file for the readers that only take a path,
// and the contract every target checks on a rejected input.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace thermo::fuzz {

inline std::string AsString(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// A file under the system temporary folder holding the current input; one
// folder per process, so parallel fuzzers and replays do not share it, removed
// when the process exits normally. The file name ends in `name` (the readers'
// messages name it).
class TempFolder {
 public:
  TempFolder()
      : dir_(std::filesystem::temp_directory_path() /
             ("thermo-fuzz-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(dir_);
  }
  ~TempFolder() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

inline std::filesystem::path WriteTempInput(const std::uint8_t* data, std::size_t size,
                                            const std::string& name) {
  static const TempFolder folder;
  const std::filesystem::path file = folder.dir() / name;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", file.string().c_str());
    std::abort();
  }
  return file;
}

// A rejection must explain itself and name the input; anything else is a
// finding (abort, so libFuzzer and the replay test both report it). With the
// environment variable THERMO_FUZZ_VERBOSE set, prints whether the input was
// accepted and the rejection message (for curating the seed corpora).
inline void CheckRejection(bool ok, const std::string& error, const std::string& source) {
  if (std::getenv("THERMO_FUZZ_VERBOSE") != nullptr)
    std::fprintf(stderr, "fuzz: %s %s\n", ok ? "accepted" : "rejected:", ok ? "" : error.c_str());
  if (ok) return;
  if (error.empty() || error.find(source) == std::string::npos) {
    std::fprintf(stderr, "fuzz: rejection without a message naming '%s': '%s'\n", source.c_str(),
                 error.c_str());
    std::abort();
  }
}

}  // namespace thermo::fuzz
