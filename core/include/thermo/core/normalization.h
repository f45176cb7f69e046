// Cache of normalization constants Z (docs/z-math.md): every value is keyed by
// what it depends on — label, n, K, box width Δ, energy parameters, estimator,
// sample count, seed and the neighbour graph — so a cached value is exactly the
// value a fresh computation would give. Backed by an in-memory map (online
// mode) and a versioned line-format file (offline mode, paper §IV-C: "the
// normalization constant is approximated offline").
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <string>

#include "thermo/core/energy.h"
#include "thermo/core/estimators.h"

namespace thermo::core {

struct ZCacheKey {
  WindowLabel label = WindowLabel::kClosed;
  int n = 0;
  int k = 0;
  double box_width = 0.0;  // 0 for the paper estimator (it has no box)
  EnergyParams params;
  ZEstimatorKind estimator = ZEstimatorKind::kSobol;
  std::int64_t n_samples = 0;
  std::uint64_t seed = 0;
  std::uint64_t graph_hash = 0;  // neighbour graph (and paper clusters) hash
  // Canonical one-line form (no tabs; doubles in hexadecimal so they round-trip).
  std::string ToString() const;
};

// Thread-safe map from keys to estimates with a text file format:
//   line 1: "thermo-zcache 1"
//   then one entry per line: key <TAB> log_z <TAB> std_error <TAB> ess <TAB> n_samples
// Lines starting with '#' are comments.
class ZCache {
 public:
  bool Lookup(const ZCacheKey& key, ZEstimate* estimate) const;
  void Insert(const ZCacheKey& key, const ZEstimate& estimate);
  std::size_t size() const;
  void Clear();
  // Writes every entry; false with *error naming the path on failure.
  bool Save(const std::string& path, std::string* error) const;
  // Merges the file's entries; false with *error naming the path and line for
  // a missing file, a wrong version header or a malformed line.
  bool Load(const std::string& path, std::string* error);

 private:
  mutable std::mutex mutex_;
  std::map<std::string, ZEstimate> entries_;
};

// The process-wide cache LabelWindow uses when LabelingOptions::z_cache is null.
ZCache& DefaultZCache();

}  // namespace thermo::core
