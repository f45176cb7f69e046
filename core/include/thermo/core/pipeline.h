// The whole detection and labeling pipeline of the paper (Sections III and IV)
// as one call: thermal cloud in, walls and labelled windows out, with timings
// and the first stage that failed. Each stage is also callable on its own
// through its own header; this file only wires them.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "thermo/core/cloud_quality.h"
#include "thermo/core/thermal_cloud.h"

namespace thermo::core {

struct LogStatModel;  // label_model.h (which includes this header)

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

struct PipelineOptions {
  Variant variant = Variant::kRobust;
  Season season = Season::kAuto;
  unsigned seed = 0;  // for every random choice inside the pipeline (samplers, RANSAC)
  // --- Extensions (defaults as in DetectionOptions / LabelingOptions) ---
  int samples_per_window = 64;  // octree subsample per window handed to labeling
  int k_neighbours = 4;         // K of the labeling's d(x_j, K)
  // Worker threads of the parallel stages (normals, the labeling's Z
  // estimators); 0 = all cores. The result does not depend on it.
  int threads = 0;
  // When set, each stage runs its own variant and `variant` is ignored.
  std::optional<StageVariants> stages;
  // The robust labeler's model (label_model.h), shared so that copies of the
  // options do not copy it. Required when the labeling stage is
  // Labeler::kRobust (IsValid fails without one); the harness passes
  // scenarios::DefaultLabelModel() or the file of `--model`.
  std::shared_ptr<const LogStatModel> label_model;
  // Returns false and fills *error when an option is out of range or the
  // robust labeler has no label_model (delegates to DetectionOptions::IsValid
  // and LabelingOptions::IsValid of the options RunPipeline derives).
  bool IsValid(std::string* error) const;
};

struct PipelineResult {
  bool ok = false;
  std::string failed_stage;  // empty when ok
  std::string failure;       // why, in words a user can act on
  WallResult walls;
  std::vector<DetectedWindow> windows;
  std::vector<StageTiming> timings;
  std::size_t input_points = 0;
  std::size_t wall_points = 0;           // after floor/ceiling removal and the wall filter
  std::size_t candidate_points = 0;      // after the temperature threshold
  std::vector<double> wall_threshold_c;  // DetectionResult::wall_threshold_c
  Season season = Season::kHeating;      // the detection's season (DetectionResult::season)
  // The room's temperature frame the labeling used (label_context.h: season
  // sign and the room's wall-to-frame contrast).
  double frame_sign = 1.0;
  double frame_scale_k = 1.0;
  // The plausibility checks of the input cloud (cloud_quality.h).
  CloudQuality quality;
};

// Runs every stage in order. Never throws for bad input: an empty cloud, NaN
// temperatures or a failed stage give ok == false with failed_stage and failure.
PipelineResult RunPipeline(const ThermalCloud& cloud, const PipelineOptions& options);

}  // namespace thermo::core
