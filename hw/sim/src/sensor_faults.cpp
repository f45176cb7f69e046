// InjectSensorFaults (sim_backend.h): the recording faults of a scenario's
// `faults` section, applied to what the simulated devices delivered.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "thermo/hw/sim/sim_backend.h"

namespace thermo::hw::simbackend {

namespace {

constexpr std::uint16_t kRawFullScale = 65535;

bool Listed(const std::vector<sim::FrameRef>& frames, int station, int image) {
  return std::any_of(frames.begin(), frames.end(), [&](const sim::FrameRef& f) {
    return f.station == station && f.image == image;
  });
}

void Decode(ThermalImage* image) {
  image->celsius.resize(image->raw.size());
  for (std::size_t i = 0; i < image->raw.size(); ++i)
    image->celsius[i] = DecodeOptrisRaw(image->raw[i]);
}

// SplitMix64 of x as a uniform number in [0, 1).
double Uniform(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  x ^= x >> 31;
  return static_cast<double>(x >> 11) * 0x1.0p-53;
}

double WrapPi(double a) {
  const double two_pi = 6.283185307179586;
  a = std::fmod(a, two_pi);
  if (a > 0.5 * two_pi) a -= two_pi;
  if (a < -0.5 * two_pi) a += two_pi;
  return a;
}

}  // namespace

void InjectSensorFaults(const sim::FaultSpec& faults, int station, std::uint64_t seed,
                        StationData* data) {
  std::vector<ThermalImage>& images = data->images;
  for (int k = 0; k < static_cast<int>(images.size()); ++k) {
    ThermalImage& image = images[static_cast<std::size_t>(k)];
    if (Listed(faults.dead_frames, station, k)) {
      std::fill(image.raw.begin(), image.raw.end(), std::uint16_t{0});
      Decode(&image);
    }
    if (Listed(faults.constant_frames, station, k) && !image.raw.empty()) {
      std::vector<std::uint16_t> sorted = image.raw;
      std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
      std::fill(image.raw.begin(), image.raw.end(), sorted[sorted.size() / 2]);
      Decode(&image);
    }
    if (Listed(faults.saturated_frames, station, k)) {
      // A glare disc at the image centre covering a third of the frame.
      const double r2 = static_cast<double>(image.width) * image.height / (3.0 * 3.141592653589793);
      for (int v = 0; v < image.height; ++v)
        for (int u = 0; u < image.width; ++u) {
          const double du = u - 0.5 * (image.width - 1), dv = v - 0.5 * (image.height - 1);
          if (du * du + dv * dv <= r2)
            image.raw[static_cast<std::size_t>(v) * image.width + u] = kRawFullScale;
        }
      Decode(&image);
    }
  }
  if (faults.head_angle_time_shift_s != 0 && images.size() > 1) {
    // The head's angular rate between consecutive frames (the last frame
    // takes its predecessor's), from the recorded angles and timestamps.
    std::vector<double> shifted(images.size());
    for (std::size_t k = 0; k < images.size(); ++k) {
      const std::size_t a = k + 1 < images.size() ? k : k - 1;
      const double dt = images[a + 1].timestamp_s - images[a].timestamp_s;
      const double rate =
          dt > 0 ? WrapPi(images[a + 1].head_angle_rad - images[a].head_angle_rad) / dt : 0.0;
      shifted[k] = images[k].head_angle_rad + rate * faults.head_angle_time_shift_s;
    }
    for (std::size_t k = 0; k < images.size(); ++k) images[k].head_angle_rad = shifted[k];
  }
  if (faults.outlier_fraction > 0) {
    const std::uint64_t stream = DeriveSeed(seed, 11, static_cast<std::uint64_t>(station));
    for (std::size_t i = 0; i < data->scan.points_scanner.size(); ++i) {
      if (Uniform(stream ^ (i * 0xd1b54a32d192ed03ull)) < faults.outlier_fraction)
        data->scan.points_scanner[i] *= static_cast<float>(faults.outlier_scale);
    }
  }
  if (faults.length_unit_m != 1.0) {
    const float scale = static_cast<float>(1.0 / faults.length_unit_m);
    for (Eigen::Vector3f& p : data->scan.points_scanner) p *= scale;
  }
}

}  // namespace thermo::hw::simbackend
