// DetectWindows: the paper's Section III in order — normals, floor/ceiling
// removal, projection, walls (Algorithm 1 or robust), wall filter, threshold,
// clustering (Algorithm 2 or kd-tree), window rectangles with octree subsamples
// — with per-stage timings and the first failing stage.
#include "thermo/core/detection.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>

#include "thermo/core/opening.h"
#include "thermo/core/projection.h"

namespace thermo::core {

bool DetectionOptions::IsValid(std::string* error) const {
  if (samples_per_window < 1 || samples_per_window > 1000000) {
    if (error) *error = "samples_per_window must be in [1, 1000000]";
    return false;
  }
  if (min_points < 1) {
    if (error) *error = "min_points must be >= 1";
    return false;
  }
  return normals.IsValid(error) && floor_ceiling.IsValid(error) && walls.IsValid(error) &&
         wall_filter.IsValid(error) && threshold.IsValid(error) && clustering.IsValid(error) &&
         window_rect.IsValid(error);
}

namespace {

class StageClock {
 public:
  explicit StageClock(DetectionResult* result) : result_(result) {}
  // Records the time since the previous call under name.
  void Lap(const char* name) {
    const auto now = std::chrono::steady_clock::now();
    result_->timings.push_back({name, std::chrono::duration<double>(now - last_).count()});
    last_ = now;
  }

 private:
  DetectionResult* result_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

DetectionResult Fail(DetectionResult result, const char* stage, std::string failure) {
  result.ok = false;
  result.failed_stage = stage;
  result.failure = std::move(failure);
  return result;
}

// The options every stage runs with: the variant of each stage (all the same
// without per_stage_variants; only the walls and the wall filter have a
// literal reading of their own) and the shared season, samples, seed and threads.
DetectionOptions StageOptions(const DetectionOptions& input_options) {
  DetectionOptions options = input_options;
  if (!options.per_stage_variants) {
    options.walls.variant = options.variant;
    options.wall_filter.variant = options.variant;
    options.threshold.variant = options.variant;
    options.clustering.variant = options.variant;
    options.window_rect.variant = options.variant;
  }
  for (Variant* variant :
       {&options.threshold.variant, &options.clustering.variant, &options.window_rect.variant})
    if (*variant == Variant::kPaperLiteral) *variant = Variant::kPaper;
  options.threshold.season = options.season;
  options.window_rect.samples_per_window = options.samples_per_window;
  options.window_rect.seed = options.seed;
  options.normals.threads = options.threads;
  return options;
}

// "" when the cloud is usable, else the input stage's failure message.
std::string InputFailure(const ThermalCloud& cloud, const DetectionOptions& options) {
  if (cloud.empty()) return "the point cloud is empty";
  if (!cloud.IsConsistent())
    return "the cloud's arrays differ in length (points " + std::to_string(cloud.size()) +
           ", temperature " + std::to_string(cloud.temperature_c.size()) + ", reflectance " +
           std::to_string(cloud.reflectance.size()) + ")";
  if (cloud.size() >= std::numeric_limits<std::uint32_t>::max())
    return "more than 2^32 - 1 points are not supported";
  if (cloud.size() < options.min_points)
    return "too few points (" + std::to_string(cloud.size()) + "); need at least " +
           std::to_string(options.min_points);
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (!cloud.points_data[i].allFinite())
      return "point " + std::to_string(i) + " has a non-finite coordinate; remove such points";
  return "";
}

// The wall detection's input: the non-horizontal points and normals projected
// to the floor with their surface weights and heights, and the floor and
// ceiling points that bound the room (the robust walls infer an occluded wall
// from them).
WallInput MakeWallInput(const ThermalCloud& cloud, const NormalResult& normals,
                        const FloorCeilingResult& floor_ceiling) {
  WallInput wall_input;
  wall_input.points_floor = ProjectToFloor(cloud.points_data, floor_ceiling.kept);
  wall_input.normals_floor = ProjectNormalsToFloor(normals.normals, floor_ceiling.kept);
  wall_input.weights = SurfaceWeights(cloud.points_data, normals.normals, cloud.station,
                                      cloud.station_origins_data, floor_ceiling.kept);
  wall_input.heights.resize(floor_ceiling.kept.size());
  for (std::size_t j = 0; j < floor_ceiling.kept.size(); ++j)
    wall_input.heights[j] = cloud.points_data[floor_ceiling.kept[j]].z();
  wall_input.horizontal_points_floor = ProjectToFloor(cloud.points_data, floor_ceiling.removed);
  wall_input.horizontal_heights.resize(floor_ceiling.removed.size());
  for (std::size_t j = 0; j < floor_ceiling.removed.size(); ++j)
    wall_input.horizontal_heights[j] = cloud.points_data[floor_ceiling.removed[j]].z();
  wall_input.has_span = floor_ceiling.has_floor && floor_ceiling.has_ceiling;
  wall_input.floor_z = floor_ceiling.floor_z;
  wall_input.ceiling_z = floor_ceiling.ceiling_z;
  return wall_input;
}

// The stages after the wall filter: the walls' ray crossings (once, for the
// season vote and the robust rectangles' openings when either needs them),
// the threshold, the clustering and the rectangles, into *result (whose
// timings `clock` records). nullptr, or the stage that failed with its
// message in *failure.
const char* DetectOnWalls(const ThermalCloud& cloud, DetectionOptions options,
                          const WallFilterResult& wall_points, StageClock* clock,
                          DetectionResult* result, std::string* failure) {
  const bool season_vote =
      options.season_from_openings && options.threshold.variant == Variant::kRobust &&
      options.threshold.season == Season::kAuto && options.window_rect.use_openings;
  const bool robust_openings =
      options.window_rect.variant == Variant::kRobust && options.window_rect.use_openings;
  const OpeningOptions crossing_options = CrossingOptions(options.window_rect, wall_points);
  const std::vector<WallCrossing> crossings =
      season_vote || robust_openings ? ComputeWallCrossings(cloud, result->walls, crossing_options)
                                     : std::vector<WallCrossing>{};
  // Which tail holds the windows: the openings tell (a heater's warm plume
  // outweighs the windows' cold tail in some rooms; see SeasonFromOpenings).
  if (season_vote) {
    const std::vector<Opening> openings = FindOpenings(crossings, crossing_options);
    const SeasonVote vote =
        SeasonFromOpenings(cloud, result->walls, wall_points.indices, wall_points.wall, openings);
    if (vote.season != Season::kAuto) options.threshold.season = vote.season;
  }
  const ThresholdResult threshold = ThresholdTemperatures(cloud.temperature_c, wall_points.indices,
                                                          wall_points.wall, options.threshold);
  result->candidate_points = threshold.candidates.size();
  result->season = threshold.season;
  if (threshold.ok) {
    result->wall_threshold_c.assign(threshold.wall_threshold_c.begin(),
                                    threshold.wall_threshold_c.end());
  }
  clock->Lap("threshold");
  if (!threshold.ok) {
    *failure = threshold.failure;
    return "threshold";
  }
  // The walls' own temperatures (one-sided, robust threshold) are the
  // reference of the rectangles' contrast tests too.
  if (options.threshold.variant == Variant::kRobust)
    options.window_rect.wall_reference_c = threshold.wall_reference_c;
  const ClusteringResult clusters =
      ClusterPoints(cloud.points_data, threshold.candidates, options.clustering);
  clock->Lap("clustering");
  if (!clusters.ok) {
    *failure = clusters.failure;
    return "clustering";
  }
  WindowRectResult windows =
      robust_openings
          ? FitWindowRectangles(cloud, clusters, result->walls, wall_points, options.window_rect,
                                crossings)
          : FitWindowRectangles(cloud, clusters, result->walls, wall_points, options.window_rect);
  clock->Lap("window_rect");
  result->windows = std::move(windows.windows);
  return nullptr;
}

DetectionResult Detect(const ThermalCloud& cloud, const DetectionOptions& input_options) {
  DetectionResult result;
  result.input_points = cloud.size();
  std::string error;
  if (!input_options.IsValid(&error)) return Fail(std::move(result), "options", error);
  DetectionOptions options = StageOptions(input_options);
  if (std::string why = InputFailure(cloud, options); !why.empty())
    return Fail(std::move(result), "input", std::move(why));

  StageClock clock(&result);
  const NormalResult normals = EstimateNormals(cloud.points_data, options.normals);
  clock.Lap("normals");
  const FloorCeilingResult floor_ceiling =
      RemoveFloorCeiling(cloud.points_data, normals.normals, options.floor_ceiling);
  clock.Lap("floor_ceiling");
  if (floor_ceiling.kept.size() < 4 * options.walls.min_wall_points)
    return Fail(
        std::move(result), "floor_ceiling",
        "only " + std::to_string(floor_ceiling.kept.size()) +
            " points are left after removing horizontal surfaces; the cloud holds no walls");
  const WallInput wall_input = MakeWallInput(cloud, normals, floor_ceiling);
  clock.Lap("projection");
  result.walls = DetectWalls(wall_input, options.walls);
  clock.Lap("walls");
  if (!result.walls.ok) return Fail(std::move(result), "walls", result.walls.failure);

  VerticalSpan span;
  span.has_floor = floor_ceiling.has_floor;
  span.floor_z = floor_ceiling.floor_z;
  span.has_ceiling = floor_ceiling.has_ceiling;
  span.ceiling_z = floor_ceiling.ceiling_z;
  const WallFilterResult wall_points = FilterWallPoints(cloud.points_data, floor_ceiling.kept,
                                                        result.walls, span, options.wall_filter);
  for (int k = 0; k < 4; ++k) result.walls.walls[k].support = wall_points.support[k];
  result.wall_points = wall_points.indices.size();
  clock.Lap("wall_filter");
  if (wall_points.indices.empty())
    return Fail(std::move(result), "wall_filter", "no point lies on the detected walls");
  if (const char* stage =
          DetectOnWalls(cloud, std::move(options), wall_points, &clock, &result, &error))
    return Fail(std::move(result), stage, std::move(error));
  result.ok = true;
  return result;
}

}  // namespace

DetectionResult DetectWindows(const ThermalCloud& cloud, const DetectionOptions& options) {
  try {
    return Detect(cloud, options);
  } catch (const std::exception& e) {  // e.g. std::bad_alloc on a huge cloud
    DetectionResult result;
    result.input_points = cloud.size();
    result.failed_stage = "internal";
    result.failure = std::string("unexpected error: ") + e.what();
    return result;
  }
}

}  // namespace thermo::core
