// Small device interfaces of the hardware layer: the laser scanner, the
// thermal camera, the scanner head that turns the camera, and the odometry pose
// source. Back-ends: simulated (hw/sim), replay from a dataset folder
// (replay.h) and an analytic box room test double (synthetic_devices.h).
// Thread safety: a device object is used by one thread at a time (acquisition
// is sequential, as on the robot); distinct device objects may be used from
// different threads concurrently.
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "thermo/hw/dataset.h"

namespace thermo::hw {

// Settings a scanner accepts before a scan (Riegl VZ-400 datasheet defaults).
struct ScannerSettings {
  double step_deg = 0.2;
  double elevation_min_deg = -40.0;
  double elevation_max_deg = 60.0;
};

class LaserScanner {
 public:
  virtual ~LaserScanner() = default;
  // Validates and applies the settings; false with *error naming the bad field.
  virtual bool Configure(const ScannerSettings& settings, std::string* error) = 0;
  // One full 360° scan in the scanner frame, timestamps filled. False with *error on failure.
  virtual bool Scan(ScanFrame* frame, std::string* error) = 0;
};

class ScannerHead {
 public:
  virtual ~ScannerHead() = default;
  // Turns the head (and the camera on it) to angle_rad about the scanner z axis.
  virtual bool TurnTo(double angle_rad, std::string* error) = 0;
  // The current head angle in radians.
  virtual double Angle() const = 0;
};

// A head that turns exactly to the commanded angle and reports it back: the
// simulated, replayed and synthetic back-ends share it (a real head would read
// its encoder instead). Rejects a non-finite angle.
class ExactHead final : public ScannerHead {
 public:
  bool TurnTo(double angle_rad, std::string* error) override;
  double Angle() const override { return angle_; }

 private:
  double angle_ = 0.0;
};

class ThermalCamera {
 public:
  virtual ~ThermalCamera() = default;
  // One frame at the current head angle: raw 16-bit, °C and metadata
  // (head_angle_rad is the head's angle when the frame was taken).
  virtual bool Grab(ThermalImage* image, std::string* error) = 0;
};

class PoseSource {
 public:
  virtual ~PoseSource() = default;
  // Odometry pose T_data_scanner of station i (identity for station 0).
  virtual bool Odometry(int station, Eigen::Isometry3d* T_data_scanner, std::string* error) = 0;
};

}  // namespace thermo::hw
