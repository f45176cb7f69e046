// The Z cache and its versioned text file (normalization.h).
#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "thermo/core/normalization.h"

namespace thermo::core {
namespace {

constexpr const char* kHeader = "thermo-zcache 1";

std::string Hex(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%a", value);
  return buffer;
}

std::string Exact(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.17g", value);
  return buffer;
}

}  // namespace

std::string ZCacheKey::ToString() const {
  char graph[32];
  std::snprintf(graph, sizeof(graph), "%016" PRIx64, graph_hash);
  std::ostringstream out;
  out << "label=" << core::ToString(label) << " n=" << n << " K=" << k
      << " delta=" << Hex(box_width) << " a_var=" << Hex(params.a_var)
      << " a_smooth=" << Hex(params.a_smooth) << " a_rough=" << Hex(params.a_rough)
      << " T=" << Hex(params.temperature) << " estimator=" << core::ToString(estimator)
      << " N=" << n_samples << " seed=" << seed << " graph=" << graph;
  return out.str();
}

bool ZCache::Lookup(const ZCacheKey& key, ZEstimate* estimate) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = entries_.find(key.ToString());
  if (it == entries_.end()) return false;
  *estimate = it->second;
  return true;
}

void ZCache::Insert(const ZCacheKey& key, const ZEstimate& estimate) {
  std::lock_guard<std::mutex> lock(mutex_);
  entries_[key.ToString()] = estimate;
}

std::size_t ZCache::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.size();
}

void ZCache::Clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  entries_.clear();
}

bool ZCache::Save(const std::string& path, std::string* error) const {
  std::ofstream out(path);
  if (!out) {
    if (error != nullptr) *error = "cannot write Z cache file '" + path + "'";
    return false;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  out << kHeader << "\n# key\tlog_z\tstd_error\tess\tn_samples\n";
  for (const auto& [key, estimate] : entries_) {
    out << key << '\t' << Exact(estimate.log_z) << '\t' << Exact(estimate.std_error) << '\t'
        << Exact(estimate.ess) << '\t' << estimate.n_samples << '\n';
  }
  out.flush();
  if (!out) {
    if (error != nullptr) *error = "failed writing Z cache file '" + path + "'";
    return false;
  }
  return true;
}

bool ZCache::Load(const std::string& path, std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  std::ifstream in(path);
  if (!in) return fail("cannot open Z cache file '" + path + "'");
  std::string line;
  if (!std::getline(in, line) || line != kHeader) {
    return fail("Z cache file '" + path + "' line 1: expected header '" + kHeader + "'");
  }
  std::vector<std::pair<std::string, ZEstimate>> parsed;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    std::size_t start = 0;
    for (std::size_t tab = line.find('\t'); tab != std::string::npos;
         tab = line.find('\t', start)) {
      fields.push_back(line.substr(start, tab - start));
      start = tab + 1;
    }
    fields.push_back(line.substr(start));
    if (fields.size() != 5) {
      return fail("Z cache file '" + path + "' line " + std::to_string(line_number) +
                  ": expected 5 tab-separated fields, found " + std::to_string(fields.size()));
    }
    ZEstimate estimate;
    try {
      std::size_t used = 0;
      estimate.log_z = std::stod(fields[1], &used);
      estimate.std_error = std::stod(fields[2]);
      estimate.ess = std::stod(fields[3]);
      estimate.n_samples = std::stoll(fields[4]);
    } catch (const std::exception&) {
      return fail("Z cache file '" + path + "' line " + std::to_string(line_number) +
                  ": a number does not parse");
    }
    parsed.emplace_back(fields[0], estimate);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& [key, estimate] : parsed) entries_[key] = estimate;
  return true;
}

ZCache& DefaultZCache() {
  static ZCache cache;
  return cache;
}

}  // namespace thermo::core
