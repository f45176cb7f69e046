// The types every stage of the pipeline shares: the variants and stage
// choices, window labels and seasons, walls, detected windows and stage
// timings. The thermal cloud, the pipeline's input, is thermal_cloud.h
// (included here): hw/ writes it, so it is part of the mapped-cloud contract
// and of the simulation id, and stays in its own header. The orchestrator
// that wires the stages is pipeline.h.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "thermo/core/thermal_cloud.h"

namespace thermo::core {

// Which version of every stage to run: the paper's algorithms with every choice
// the text leaves open made in their favour (kPaper, docs/paper-baseline.md),
// the same read literally (kPaperLiteral: Algorithm 1 as printed and a ±0.10 m
// wall band; the other stages are kPaper's), or the project's robust variants.
// Finer per-stage choices: StageVariants below.
enum class Variant { kPaper, kRobust, kPaperLiteral };

// Window labels of the paper (Section II): closed (C), open (O), damaged (D).
enum class WindowLabel { kClosed = 0, kOpen = 1, kDamaged = 2 };
inline constexpr int kNumLabels = 3;
const char* ToString(WindowLabel label);  // "closed" | "open" | "damaged"

// Which tail of the temperature distribution holds the windows (paper §III-B):
// cold in the heating season, warm in the cooling season.
enum class Season { kAuto, kHeating, kCooling };

// A wall as a line in the floor plane of frame D: points p with n·p = offset,
// n a unit normal pointing into the room (towards the scanner at the origin).
struct WallLine {
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();
  double offset = 0.0;
  std::size_t support = 0;  // points within the wall-filter distance
  // The wall was not seen but inferred (robust walls, one completely occluded
  // wall placed at the room's observed extent; see walls.h).
  bool inferred = false;
};

struct WallResult {
  bool ok = false;
  std::array<WallLine, 4> walls{};  // in counter-clockwise order around the room
  double confidence = 0.0;          // paper: corners with enough points / 4
  int iterations = 0;
  std::string failure;  // empty when ok
  // A remark on an ok result, e.g. which wall was inferred and why.
  std::string note;
};

// A detected window: a rectangle on a wall, corners in frame D (metres), in
// the order bottom-left, bottom-right, top-right, top-left seen from inside.
struct DetectedWindow {
  int wall = -1;  // index into WallResult::walls
  std::array<Eigen::Vector3d, 4> corners_data{};
  std::size_t cluster_points = 0;              // candidate points in the cluster
  std::vector<Eigen::Vector3f> sample_points;  // octree subsample used for labeling
  std::vector<float> sample_temperature_c;
  WindowLabel label = WindowLabel::kClosed;
  std::array<double, kNumLabels> posterior{};  // P(label | t), equal priors
  std::array<double, kNumLabels> energy{};     // E_L(t)
  double p_error = 1.0;                        // 1 − max posterior (paper Table III)
  // False when labeling had no evidence (too few coloured samples); label is
  // then the default and the posterior uniform, and scoring counts the window
  // as unlabelled (scenarios/README.md).
  bool labeled = true;
};

struct StageTiming {
  std::string stage;
  double seconds = 0.0;
};

// The labeler of a per-stage choice: the paper's (Table II energies, the
// paper's Z estimator), the paper's energy forms with the weights and box
// width fitted on the training suite (FittedTableTwoLabelParams, label_fit.h;
// Z on the box), or the robust model (label_model.h).
enum class Labeler { kPaper, kPaperFitted, kRobust };

// One variant per detection stage and the labeler (thermo --stage). kPaperLiteral
// differs from kPaper only in the walls and the wall filter.
struct StageVariants {
  Variant walls = Variant::kRobust;
  Variant wall_filter = Variant::kRobust;
  Variant threshold = Variant::kRobust;
  Variant clustering = Variant::kRobust;
  Variant window_rect = Variant::kRobust;
  Labeler labeling = Labeler::kRobust;
  // Every stage as `variant` runs it (Labeler::kPaper for both paper variants).
  static StageVariants Of(Variant variant);
};

}  // namespace thermo::core
