// Atomic dataset folders and their completion marker, manifest.json
// (docs/file-formats.md). A dataset is written into a sibling staging folder
// and renamed into place when complete; a replaced dataset is swapped out in
// one rename. manifest.json, written last, records the dataset's name, seed,
// point counts and the size and digest of every part, so that `thermo run` and
// `thermo score` refuse a folder that is incomplete or mixes parts of
// different simulations.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace thermo::scenarios {

inline constexpr const char* kManifestFile = "manifest.json";
inline constexpr const char* kManifestFormat = "thermo-dataset-manifest/1";

struct ManifestFile {
  std::string path;  // relative to the dataset folder, '/'-separated
  std::uint64_t bytes = 0;
  std::string fnv1a64;  // HashHex of the file's bytes
};

struct DatasetManifest {
  std::string name;
  std::uint64_t seed = 0;
  std::size_t stations = 0;
  std::size_t scan_points = 0;
  std::size_t thermal_images = 0;
  std::size_t mapped_points = 0;    // vertices of mapped/cloud.ply
  std::size_t truth_points = 0;     // records of truth/labels.bin
  std::vector<ManifestFile> files;  // sorted by path; manifest.json itself excluded
};

// Whether `thermo simulate --out dir` may write dir: a missing or empty folder
// always; a non-empty one only with replace and only when it holds a dataset
// (dataset.yaml or manifest.json), so that --force never deletes a folder of
// other files. False with *error saying why and what to do.
bool CheckDatasetDestination(const std::filesystem::path& dir, bool replace, std::string* error);

// Writes a dataset atomically: removes stale staging folders of dir left by
// killed writers (only siblings named .<dir>.thermo-tmp-<pid> whose process is
// gone and which hold a file thermo writes), creates a staging sibling,
// calls write_parts(staging, error), lists and digests every file it wrote
// into *manifest's files, writes manifest.json last, then renames the staging
// folder to dir (a missing or empty dir) or exchanges it with the existing
// dataset in one rename (replace) and deletes the old one. A kill at any point
// leaves dir as the complete old dataset or the complete new one. False with
// *error when a part or a rename fails; dir is then unchanged.
bool WriteDatasetAtomically(
    const std::filesystem::path& dir, bool replace,
    const std::function<bool(const std::filesystem::path&, std::string*)>& write_parts,
    DatasetManifest manifest, std::string* error);

// Reads dir/manifest.json and checks the folder against it: every listed file
// is present with the recorded size and digest, every path of `required` is
// listed, and dataset.yaml (name, seed) and truth/ground_truth.json (room)
// agree with the manifest when listed. False with *error naming the folder,
// what disagrees and the fix (rerun thermo simulate --force).
bool CheckDatasetFolder(const std::filesystem::path& dir, const std::vector<std::string>& required,
                        DatasetManifest* manifest, std::string* error);

// The advice every refusal of CheckDatasetFolder ends with.
std::string ResimulateAdvice(const std::filesystem::path& dir);

}  // namespace thermo::scenarios
