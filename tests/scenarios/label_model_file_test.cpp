// The label model file (thermo-label-model/1, scenarios/label_model_file.h):
// the committed models/label_model.json is the pinned default, bit for bit;
// the writer and reader round-trip every double;
// the reader refuses bad files naming the file, the JSON path and what is
// allowed; and result.json keeps each window's `labeled` flag for scoring.
#include "thermo/scenarios/label_model_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "thermo/scenarios/suite_runner.h"
#include "three_window_room.h"

namespace thermo::scenarios {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kCommitted = fs::path(THERMO_SOURCE_DIR) / "models" / "label_model.json";

std::string ReadText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Every field of two models equal, doubles bit for bit.
void ExpectSameModel(const core::LogStatModel& a, const core::LogStatModel& b) {
  for (int l = 0; l < core::kNumLabels; ++l) {
    EXPECT_TRUE(SameBits(a.labels[l].var_mean, b.labels[l].var_mean)) << l;
    EXPECT_TRUE(SameBits(a.labels[l].var_width, b.labels[l].var_width)) << l;
    EXPECT_TRUE(SameBits(a.labels[l].ratio_mean, b.labels[l].ratio_mean)) << l;
    EXPECT_TRUE(SameBits(a.labels[l].ratio_width, b.labels[l].ratio_width)) << l;
    for (int k = 0; k < core::kNumContextFeatures; ++k) {
      EXPECT_TRUE(SameBits(a.context[l][k].mean, b.context[l][k].mean)) << l << " " << k;
      EXPECT_TRUE(SameBits(a.context[l][k].width, b.context[l][k].width)) << l << " " << k;
    }
  }
  for (int k = 0; k < core::kNumContextFeatures; ++k) {
    EXPECT_TRUE(SameBits(a.open_second[k].mean, b.open_second[k].mean)) << k;
    EXPECT_TRUE(SameBits(a.open_second[k].width, b.open_second[k].width)) << k;
  }
  EXPECT_TRUE(SameBits(a.box_width, b.box_width));
  EXPECT_TRUE(SameBits(a.variance_floor_k2, b.variance_floor_k2));
  EXPECT_TRUE(SameBits(a.roughness_floor_k, b.roughness_floor_k));
  EXPECT_TRUE(SameBits(a.tail_dof, b.tail_dof));
  EXPECT_TRUE(SameBits(a.open_second_weight, b.open_second_weight));
  EXPECT_TRUE(SameBits(a.posterior_temperature, b.posterior_temperature));
  EXPECT_EQ(a.use_context, b.use_context);
  EXPECT_EQ(a.open_mixture, b.open_mixture);
  EXPECT_EQ(a.context_mask, b.context_mask);
  EXPECT_EQ(a.provenance, b.provenance);
  ASSERT_EQ(a.forest.trees.size(), b.forest.trees.size());
  for (std::size_t t = 0; t < a.forest.trees.size(); ++t) {
    ASSERT_EQ(a.forest.trees[t].size(), b.forest.trees[t].size()) << t;
    for (std::size_t i = 0; i < a.forest.trees[t].size(); ++i) {
      const core::ForestNode &x = a.forest.trees[t][i], &y = b.forest.trees[t][i];
      EXPECT_EQ(x.feature, y.feature) << t << " " << i;
      EXPECT_TRUE(SameBits(x.threshold, y.threshold)) << t << " " << i;
      EXPECT_EQ(x.left, y.left) << t << " " << i;
      EXPECT_EQ(x.right, y.right) << t << " " << i;
      for (int l = 0; l < core::kNumLabels; ++l) EXPECT_TRUE(SameBits(x.p[l], y.p[l])) << t << i;
    }
  }
}

// A two-tree forest with random thresholds and leaf frequencies.
core::LabelForest RandomForest(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto leaf = [&]() {
    core::ForestNode node;
    const double a = unit(rng), b = unit(rng) * (1.0 - a);
    node.p = {a, b, 1.0 - a - b};
    return node;
  };
  core::ForestNode split;
  split.feature = static_cast<int>(unit(rng) * core::kForestInputs);
  split.threshold = (unit(rng) - 0.5) * std::ldexp(1.0, static_cast<int>(unit(rng) * 40) - 20);
  split.left = 1;
  split.right = 2;
  core::LabelForest forest;
  forest.trees.push_back({split, leaf(), leaf()});
  forest.trees.push_back({leaf()});
  return forest;
}

// The forest member of a model file: one split on coldness, two leaves.
json SmallForest() {
  json inputs = json::array();
  for (int k = 0; k < core::kForestInputs; ++k) inputs.push_back(core::ForestInputName(k));
  return {
      {"inputs", inputs},
      {"trees", json::array({json::array({json::array({0, 0.5, 1, 2}), json::array({1.0, 0.0, 0.0}),
                                          json::array({0.0, 0.25, 0.75})})})}};
}

// The committed file holds the model fitted on train.yaml that the robust
// default runs with. Its HashLogStatModel (the key of cached Z) and its digest
// (every number and the provenance) are pinned here, so the default cannot
// change unnoticed; a refit that replaces models/label_model.json updates the
// two values (take them from this test's failure message).
constexpr std::uint64_t kCommittedHash = 0x4e5a84e7bdb8970bull;
constexpr const char* kCommittedDigest = "e482159ee19a8b41";

TEST(LabelModelFile, CommittedFileIsTheFittedDefaultBitForBit) {
  core::LogStatModel model;
  std::string error;
  ASSERT_TRUE(LoadLabelModel(kCommitted, &model, &error)) << error;
  char hash[32];
  std::snprintf(hash, sizeof hash, "0x%016llx",
                static_cast<unsigned long long>(core::HashLogStatModel(model)));
  EXPECT_EQ(core::HashLogStatModel(model), kCommittedHash) << "HashLogStatModel " << hash;
  EXPECT_EQ(LabelModelDigest(model), kCommittedDigest);
  EXPECT_EQ(model.provenance.rfind("thermo fit scenarios/suites/train.yaml", 0), 0u)
      << model.provenance;
  // The built-in default is that file's text, read by the same reader.
  EXPECT_EQ(DefaultLabelModelText(), ReadText(kCommitted));
  ExpectSameModel(DefaultLabelModel(), model);
  // The file is exactly what the writer makes of the model.
  EXPECT_EQ(LabelModelToJson(model), ReadText(kCommitted));
}

TEST(LabelModelFile, EveryDoubleRoundTrips) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  // Positive numbers with random mantissas over most of the exponent range,
  // including subnormals; means take either sign.
  auto positive = [&]() { return std::ldexp(0.5 + 0.5 * unit(rng), exponent(rng)); };
  auto any = [&]() { return (unit(rng) < 0.5 ? -1.0 : 1.0) * positive(); };
  core::LogStatModel model = DefaultLabelModel();
  for (int trial = 0; trial < 20; ++trial) {
    for (auto& p : model.labels) {
      p = core::LogStatParams{any(), positive(), any(), positive()};
    }
    for (auto& per_label : model.context) {
      for (auto& c : per_label) c = core::ContextParams{any(), positive()};
    }
    for (auto& c : model.open_second) c = core::ContextParams{any(), positive()};
    model.labels[0].var_mean = trial == 0 ? 5e-324 : 0.1;  // smallest subnormal, inexact decimal
    model.box_width = positive();
    model.variance_floor_k2 = positive();
    model.roughness_floor_k = 1.0 / 3.0;
    model.tail_dof = trial == 0 ? std::nextafter(1.0, 2.0) : 1.0 + 10.0 * unit(rng) + 1e-9;
    model.open_second_weight = std::nextafter(1.0, 0.0);
    model.posterior_temperature = std::numeric_limits<double>::max();
    model.context_mask = static_cast<unsigned>(trial * 2654435761u) & 0xffffu;
    model.use_context = trial % 2 == 0;
    model.open_mixture = model.use_context && trial % 3 != 0;
    model.provenance = "trial " + std::to_string(trial) + " \"quoted\" \\ é\nsecond line";
    model.forest = trial % 4 == 1 ? core::LabelForest{} : RandomForest(rng);
    core::LogStatModel back;
    std::string error;
    ASSERT_TRUE(LabelModelFromJson(LabelModelToJson(model), "trial", &back, &error)) << error;
    ExpectSameModel(model, back);
    EXPECT_EQ(LabelModelDigest(model), LabelModelDigest(back));
  }
}

// A broken copy of the committed file: `edit` changes its JSON, or `text`
// replaces it.
struct BrokenModel {
  std::string name;
  std::function<void(json&)> edit;
  std::vector<std::string> expected;  // substrings of the error
};

void PrintTo(const BrokenModel& c, std::ostream* os) { *os << c.name; }

class LabelModelErrors : public ::testing::TestWithParam<BrokenModel> {};

TEST_P(LabelModelErrors, NameFileFieldAndWhatIsAllowed) {
  const BrokenModel& c = GetParam();
  json j = json::parse(ReadText(kCommitted));
  c.edit(j);
  core::LogStatModel model = DefaultLabelModel();
  const std::string digest = LabelModelDigest(model);
  std::string error;
  EXPECT_FALSE(LabelModelFromJson(j.dump(2), "broken.json", &model, &error));
  EXPECT_EQ(error.rfind("broken.json: ", 0), 0u) << error;
  for (const std::string& s : c.expected) EXPECT_NE(error.find(s), std::string::npos) << error;
  EXPECT_EQ(LabelModelDigest(model), digest) << "a refused file leaves the model untouched";
}

INSTANTIATE_TEST_SUITE_P(
    Json, LabelModelErrors,
    ::testing::Values(
        BrokenModel{"schema",
                    [](json& j) { j["schema"] = "thermo-label-model/2"; },
                    {"/schema: must be \"thermo-label-model/1\"", "thermo-label-model/2"}},
        BrokenModel{"missing_field",
                    [](json& j) { j["labels"]["open"].erase("var_width"); },
                    {"/labels/open/var_width: missing"}},
        BrokenModel{"missing_label",
                    [](json& j) { j["labels"].erase("damaged"); },
                    {"/labels/damaged: missing"}},
        BrokenModel{"unknown_field",
                    [](json& j) { j["labels"]["closed"]["var_men"] = 1.0; },
                    {"/labels/closed/var_men: unknown field", "var_mean"}},
        BrokenModel{"nan",
                    [](json& j) { j["labels"]["closed"]["ratio_mean"] = NAN; },
                    {"/labels/closed/ratio_mean: must be a finite number", "null"}},
        BrokenModel{"string_number",
                    [](json& j) { j["tail_dof"] = "2"; },
                    {"/tail_dof: must be a finite number > 0"}},
        BrokenModel{"negative_width",
                    [](json& j) { j["context"]["damaged"][3]["width"] = -0.5; },
                    {"/context/damaged/3/width: must be a finite number > 0", "-0.5"}},
        BrokenModel{
            "short_context",
            [](json& j) { j["context"]["closed"].erase(j["context"]["closed"].size() - 1); },
            {"/context/closed: must be an array of 16", "got 15 entries"}},
        BrokenModel{"feature_order",
                    [](json& j) { std::swap(j["context_features"][0], j["context_features"][1]); },
                    {"/context_features/0: must be \"coldness\"", "below_cooling"}},
        BrokenModel{"unknown_used_feature",
                    [](json& j) { j["context_used"][0] = "warmth"; },
                    {"/context_used/0: must be a feature name", "warmth", "coldness"}},
        BrokenModel{"nu_at_one",
                    [](json& j) { j["tail_dof"] = 1.0; },
                    {"/tail_dof: must be > 1 with use_context"}},
        BrokenModel{"mixture_weight",
                    [](json& j) { j["open_second_weight"] = 1.5; },
                    {"/open_second_weight: must be in (0, 1)"}},
        BrokenModel{"zero_box",
                    [](json& j) { j["box_width_k"] = 0.0; },
                    {"/box_width_k: must be a finite number > 0"}},
        BrokenModel{"bool_flag",
                    [](json& j) { j["use_context"] = 1; },
                    {"/use_context: must be true or false"}},
        BrokenModel{"mixture_without_context",
                    [](json& j) {
                      j["use_context"] = false;
                      j["tail_dof"] = 1.0;
                    },
                    {"/open_mixture: must be false when use_context is false"}},
        BrokenModel{"empty_provenance",
                    [](json& j) { j["provenance"] = ""; },
                    {"/provenance: must be a non-empty string"}},
        BrokenModel{"forest_node_shape",
                    [](json& j) {
                      j["forest"] = SmallForest();
                      j["forest"]["trees"][0][1] = json::array({1.0, 0.0});
                    },
                    {"/forest/trees/0/1: must be [feature, threshold, left, right]"}},
        BrokenModel{"forest_inputs",
                    [](json& j) {
                      j["forest"] = SmallForest();
                      j["forest"]["inputs"][16] = "variance";
                    },
                    {"/forest/inputs/16: must be \"log_variance\"", "variance"}},
        BrokenModel{"forest_feature",
                    [](json& j) {
                      j["forest"] = SmallForest();
                      j["forest"]["trees"][0][0][0] = 18;
                    },
                    {"/forest/trees/0/0/0: must be an input index in [0, 18)"}},
        BrokenModel{"forest_child_backwards",
                    [](json& j) {
                      j["forest"] = SmallForest();
                      j["forest"]["trees"][0][0][3] = 0;
                    },
                    {"label forest tree 0 node 0: left and right must be later nodes"}},
        BrokenModel{"forest_leaf_sum",
                    [](json& j) {
                      j["forest"] = SmallForest();
                      j["forest"]["trees"][0][2] = json::array({0.5, 0.25, 0.5});
                    },
                    {"tree 0 node 2: leaf frequencies must sum to 1"}},
        BrokenModel{"forest_unknown_field",
                    [](json& j) {
                      j["forest"] = SmallForest();
                      j["forest"]["depth"] = 3;
                    },
                    {"/forest/depth: unknown field", "inputs, trees"}}),
    [](const auto& info) { return info.param.name; });

TEST(LabelModelFile, TextThatIsNotAModel) {
  core::LogStatModel model;
  std::string error;
  EXPECT_FALSE(
      LabelModelFromJson("{\"schema\": \"thermo-label-model/1\",", "cut.json", &model, &error));
  EXPECT_NE(error.find("cut.json: not valid JSON"), std::string::npos) << error;
  // A number beyond the doubles is refused by the JSON reader itself.
  std::string text = ReadText(kCommitted);
  const std::string from = "\"tail_dof\": 2.0";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "\"tail_dof\": 1e999");
  EXPECT_FALSE(LabelModelFromJson(text, "inf.json", &model, &error));
  EXPECT_NE(error.find("inf.json: not valid JSON"), std::string::npos) << error;
  EXPECT_NE(error.find("1e999"), std::string::npos) << error;
  EXPECT_FALSE(LoadLabelModel("/nonexistent/model.json", &model, &error));
  EXPECT_NE(error.find("/nonexistent/model.json: cannot open"), std::string::npos) << error;
}

// Runs with different models never share a room record.
TEST(LabelModelFile, ModelEntersTheRoomInputHash) {
  sim::RoomSpec spec;
  spec.name = "hash_room";
  SuiteOptions options;
  const std::string by_default = RoomInputHash(spec, options);
  options.label_model = std::make_shared<const core::LogStatModel>(DefaultLabelModel());
  EXPECT_EQ(RoomInputHash(spec, options), by_default);
  core::LogStatModel other = DefaultLabelModel();
  other.posterior_temperature = std::nextafter(other.posterior_temperature, 2.0);
  options.label_model = std::make_shared<const core::LogStatModel>(other);
  EXPECT_NE(RoomInputHash(spec, options), by_default);
}

// result.json keeps a window labeling had no evidence for as unlabelled, so
// `thermo score` keeps it out of the predictions as the suite does.
TEST(ResultJson, UnlabelledWindowStaysUnlabelledThroughResultJson) {
  const GroundTruth truth = fixtures::ThreeWindowTruth("labeled_flag");
  core::PipelineResult result;
  result.ok = true;
  result.walls.ok = true;
  for (const TruthWindow& w : truth.windows) {
    core::DetectedWindow d;
    d.wall = w.wall;
    d.corners_data = w.corners_data;
    d.label = core::WindowLabel::kClosed;
    d.posterior = {1.0 / 3, 1.0 / 3, 1.0 / 3};
    d.p_error = 2.0 / 3;
    result.windows.push_back(d);
  }
  result.windows[1].labeled = false;
  core::PipelineResult back;
  std::string error;
  ASSERT_TRUE(PipelineResultFromJson(PipelineResultToJson(result), &back, &error)) << error;
  ASSERT_EQ(back.windows.size(), result.windows.size());
  EXPECT_TRUE(back.windows[0].labeled);
  EXPECT_FALSE(back.windows[1].labeled);
  const RoomScore direct = ScoreRoom("labeled_flag", result, truth, MappingTruth{});
  const RoomScore scored = ScoreRoom("labeled_flag", back, truth, MappingTruth{});
  int confusion_total = 0, unlabelled_total = 0;
  for (int t = 0; t < 3; ++t) {
    unlabelled_total += scored.unlabelled[t];
    for (int p = 0; p < 3; ++p) {
      confusion_total += scored.confusion[t][p];
      EXPECT_EQ(scored.confusion[t][p], direct.confusion[t][p]);
    }
    EXPECT_EQ(scored.unlabelled[t], direct.unlabelled[t]);
  }
  EXPECT_EQ(unlabelled_total, 1);
  EXPECT_EQ(confusion_total, 2);
  // A result file without the flag is refused, naming the field.
  json j = PipelineResultToJson(result);
  j["windows"][1].erase("labeled");
  EXPECT_FALSE(PipelineResultFromJson(j, &back, &error));
  EXPECT_NE(error.find("windows[1].labeled"), std::string::npos) << error;
}

// The per-wall thresholds and the detection's season go through result.json; a result without them
// (threshold stage not reached) reads back without them.
TEST(ResultJson, WallThresholdsRoundTrip) {
  core::PipelineResult result;
  result.ok = true;
  result.walls.ok = true;
  result.wall_threshold_c = {17.25, 17.25, 16.5, 18.125};
  result.season = core::Season::kCooling;
  core::PipelineResult back;
  std::string error;
  ASSERT_TRUE(PipelineResultFromJson(PipelineResultToJson(result), &back, &error)) << error;
  EXPECT_EQ(back.wall_threshold_c, result.wall_threshold_c);
  EXPECT_EQ(back.season, core::Season::kCooling);
  result.wall_threshold_c.clear();
  const json j = PipelineResultToJson(result);
  EXPECT_FALSE(j.contains("wall_threshold_c"));
  ASSERT_TRUE(PipelineResultFromJson(j, &back, &error)) << error;
  EXPECT_TRUE(back.wall_threshold_c.empty());
}

}  // namespace
}  // namespace thermo::scenarios
