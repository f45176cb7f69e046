#include "thermo/scenarios/label_model_file.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "label_model_default.h"  // generated from models/label_model.json (scenarios/CMakeLists.txt)
#include "thermo/scenarios/room_record.h"

namespace thermo::scenarios {

namespace fs = std::filesystem;
using ordered_json = nlohmann::ordered_json;
using json = nlohmann::json;

namespace {

const char* LabelName(int label) { return core::ToString(static_cast<core::WindowLabel>(label)); }
const char* FeatureName(int k) { return core::ToString(static_cast<core::ContextFeature>(k)); }

ordered_json ContextJson(const core::ContextParams& c) {
  return ordered_json{{"mean", c.mean}, {"width", c.width}};
}

ordered_json ContextArrayJson(const std::array<core::ContextParams, core::kNumContextFeatures>& a) {
  ordered_json out = ordered_json::array();
  for (const core::ContextParams& c : a) out.push_back(ContextJson(c));
  return out;
}

std::string FeatureList() {
  std::string names;
  for (int k = 0; k < core::kNumContextFeatures; ++k)
    names += (k ? ", " : "") + std::string(FeatureName(k));
  return names;
}

// Reads one JSON object field by field, failing with "SOURCE: /path: why".
class Reader {
 public:
  Reader(std::string source, std::string* error) : source_(std::move(source)), error_(error) {}

  bool Fail(const std::string& path, const std::string& why) {
    *error_ = source_ + ": " + (path.empty() ? "/" : path) + ": " + why;
    return false;
  }

  // `object` at `path` is an object with exactly the keys `keys`.
  bool Keys(const json& object, const std::string& path, const std::vector<std::string>& keys) {
    if (!object.is_object()) return Fail(path, "must be an object (got " + Shown(object) + ")");
    for (const std::string& key : keys) {
      if (!object.contains(key)) return Fail(path + "/" + key, "missing (required field)");
    }
    const std::set<std::string> allowed(keys.begin(), keys.end());
    for (auto it = object.begin(); it != object.end(); ++it) {
      if (!allowed.count(it.key())) {
        std::string list;
        for (const std::string& key : keys) list += (list.empty() ? "" : ", ") + key;
        return Fail(path + "/" + it.key(), "unknown field (allowed: " + list + ")");
      }
    }
    return true;
  }

  // A finite number; with positive, also > 0.
  bool Number(const json& value, const std::string& path, bool positive, double* out) {
    const char* wanted = positive ? "a finite number > 0" : "a finite number";
    if (!value.is_number())
      return Fail(path, std::string("must be ") + wanted + " (got " + Shown(value) + ")");
    const double v = value.get<double>();
    if (!std::isfinite(v) || (positive && !(v > 0.0))) {
      return Fail(path, std::string("must be ") + wanted + " (got " + Shown(value) + ")");
    }
    *out = v;
    return true;
  }

  bool Bool(const json& value, const std::string& path, bool* out) {
    if (!value.is_boolean()) return Fail(path, "must be true or false (got " + Shown(value) + ")");
    *out = value.get<bool>();
    return true;
  }

  bool Array(const json& value, const std::string& path, std::size_t size,
             const std::string& what) {
    if (!value.is_array() || value.size() != size) {
      return Fail(
          path, "must be an array of " + std::to_string(size) + " " + what + " (got " +
                    (value.is_array() ? std::to_string(value.size()) + " entries" : Shown(value)) +
                    ")");
    }
    return true;
  }

  bool Context(const json& value, const std::string& path, core::ContextParams* out) {
    return Keys(value, path, {"mean", "width"}) &&
           Number(value["mean"], path + "/mean", false, &out->mean) &&
           Number(value["width"], path + "/width", true, &out->width);
  }

  bool ContextArray(const json& value, const std::string& path,
                    std::array<core::ContextParams, core::kNumContextFeatures>* out) {
    if (!Array(value, path, core::kNumContextFeatures,
               "{mean, width} objects, one per context feature in /context_features order")) {
      return false;
    }
    for (int k = 0; k < core::kNumContextFeatures; ++k) {
      if (!Context(value[static_cast<std::size_t>(k)], path + "/" + std::to_string(k), &(*out)[k]))
        return false;
    }
    return true;
  }

  static std::string Shown(const json& value) {
    std::string text = value.dump();
    if (text.size() > 40) text = text.substr(0, 37) + "...";
    return text;
  }

 private:
  std::string source_;
  std::string* error_;
};

// {"inputs": [names], "trees": [[node, ...], ...]}: a split node is
// [feature, threshold, left, right], a leaf [p_closed, p_open, p_damaged].
ordered_json ForestJson(const core::LabelForest& forest) {
  ordered_json inputs = ordered_json::array(), trees = ordered_json::array();
  for (int k = 0; k < core::kForestInputs; ++k) inputs.push_back(core::ForestInputName(k));
  for (const std::vector<core::ForestNode>& tree : forest.trees) {
    ordered_json nodes = ordered_json::array();
    for (const core::ForestNode& node : tree) {
      if (node.feature < 0) {
        nodes.push_back(ordered_json::array({node.p[0], node.p[1], node.p[2]}));
      } else {
        nodes.push_back(ordered_json::array({node.feature, node.threshold, node.left, node.right}));
      }
    }
    trees.push_back(std::move(nodes));
  }
  return ordered_json{{"inputs", inputs}, {"trees", trees}};
}

std::string ForestInputList() {
  std::string names;
  for (int k = 0; k < core::kForestInputs; ++k)
    names += (k ? ", " : "") + std::string(core::ForestInputName(k));
  return names;
}

// One node of /forest/trees/T: [feature, threshold, left, right] or a leaf's
// three label frequencies. Child indices and frequency sums are checked by
// LabelForest::IsValid afterwards.
bool ForestNodeFromJson(Reader& r, const json& value, const std::string& path,
                        core::ForestNode* node) {
  const char* wanted =
      "must be [feature, threshold, left, right] (a split) or [p_closed, p_open, p_damaged] (a "
      "leaf)";
  if (!value.is_array() || (value.size() != 3 && value.size() != 4)) {
    return r.Fail(path, std::string(wanted) + " (got " + Reader::Shown(value) + ")");
  }
  if (value.size() == 3) {
    for (int label = 0; label < core::kNumLabels; ++label) {
      if (!r.Number(value[static_cast<std::size_t>(label)], path + "/" + std::to_string(label),
                    false, &node->p[label])) {
        return false;
      }
    }
    return true;
  }
  for (const std::size_t k : {0u, 2u, 3u}) {
    if (!value[k].is_number_integer()) {
      return r.Fail(path + "/" + std::to_string(k),
                    "must be a whole number (got " + Reader::Shown(value[k]) + ")");
    }
  }
  node->feature = value[0].get<int>();
  node->left = value[2].get<int>();
  node->right = value[3].get<int>();
  if (node->feature < 0 || node->feature >= core::kForestInputs) {
    return r.Fail(path + "/0", "must be an input index in [0, " +
                                   std::to_string(core::kForestInputs) + ") of /forest/inputs");
  }
  return r.Number(value[1], path + "/1", false, &node->threshold);
}

bool ForestFromJson(Reader& r, const json& j, core::LabelForest* forest) {
  if (!r.Keys(j, "/forest", {"inputs", "trees"})) return false;
  const json& inputs = j["inputs"];
  if (!r.Array(inputs, "/forest/inputs", core::kForestInputs,
               "input names (this build's: " + ForestInputList() + ")")) {
    return false;
  }
  for (int k = 0; k < core::kForestInputs; ++k) {
    const json& name = inputs[static_cast<std::size_t>(k)];
    if (!name.is_string() || name.get<std::string>() != core::ForestInputName(k)) {
      return r.Fail("/forest/inputs/" + std::to_string(k),
                    "must be \"" + std::string(core::ForestInputName(k)) + "\" (got " +
                        Reader::Shown(name) +
                        "; this build's inputs in order: " + ForestInputList() + ")");
    }
  }
  const json& trees = j["trees"];
  if (!trees.is_array() || trees.empty()) {
    return r.Fail("/forest/trees", "must be a non-empty array of trees (arrays of nodes)");
  }
  forest->trees.assign(trees.size(), {});
  for (std::size_t t = 0; t < trees.size(); ++t) {
    const std::string path = "/forest/trees/" + std::to_string(t);
    if (!trees[t].is_array() || trees[t].empty()) {
      return r.Fail(path, "must be a non-empty array of nodes");
    }
    forest->trees[t].resize(trees[t].size());
    for (std::size_t i = 0; i < trees[t].size(); ++i) {
      if (!ForestNodeFromJson(r, trees[t][i], path + "/" + std::to_string(i),
                              &forest->trees[t][i])) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace

std::string LabelModelToJson(const core::LogStatModel& model) {
  ordered_json j;
  j["schema"] = kLabelModelSchema;
  j["provenance"] = model.provenance;
  ordered_json labels = ordered_json::object();
  for (int label = 0; label < core::kNumLabels; ++label) {
    const core::LogStatParams& p = model.labels[label];
    labels[LabelName(label)] = ordered_json{{"var_mean", p.var_mean},
                                            {"var_width", p.var_width},
                                            {"ratio_mean", p.ratio_mean},
                                            {"ratio_width", p.ratio_width}};
  }
  j["labels"] = labels;
  j["box_width_k"] = model.box_width;
  j["variance_floor_k2"] = model.variance_floor_k2;
  j["roughness_floor_k"] = model.roughness_floor_k;
  j["tail_dof"] = model.tail_dof;
  j["posterior_temperature"] = model.posterior_temperature;
  j["use_context"] = model.use_context;
  ordered_json features = ordered_json::array(), used = ordered_json::array();
  for (int k = 0; k < core::kNumContextFeatures; ++k) {
    features.push_back(FeatureName(k));
    if ((model.context_mask >> k) & 1u) used.push_back(FeatureName(k));
  }
  j["context_features"] = features;
  j["context_used"] = used;
  ordered_json context = ordered_json::object();
  for (int label = 0; label < core::kNumLabels; ++label) {
    context[LabelName(label)] = ContextArrayJson(model.context[label]);
  }
  j["context"] = context;
  j["open_mixture"] = model.open_mixture;
  j["open_second_weight"] = model.open_second_weight;
  j["open_second"] = ContextArrayJson(model.open_second);
  if (model.UsesForest()) j["forest"] = ForestJson(model.forest);
  return j.dump(2) + "\n";
}

namespace {

// Whether j is an object of schema kLabelModelSchema with exactly the
// model's fields (forest optional); else false after r.Fail.
bool CheckModelFields(Reader& r, json& j) {
  if (!j.is_object())
    return r.Fail("", "must be a JSON object (schema " + std::string(kLabelModelSchema) + ")");
  if (!j.contains("schema") || !j["schema"].is_string() ||
      j["schema"].get<std::string>() != kLabelModelSchema) {
    return r.Fail("/schema", std::string("must be \"") + kLabelModelSchema + "\" (got " +
                                 (j.contains("schema") ? Reader::Shown(j["schema"]) : "nothing") +
                                 ")");
  }
  std::vector<std::string> keys = {"schema",
                                   "provenance",
                                   "labels",
                                   "box_width_k",
                                   "variance_floor_k2",
                                   "roughness_floor_k",
                                   "tail_dof",
                                   "posterior_temperature",
                                   "use_context",
                                   "context_features",
                                   "context_used",
                                   "context",
                                   "open_mixture",
                                   "open_second_weight",
                                   "open_second"};
  if (j.is_object() && j.contains("forest")) keys.push_back("forest");  // optional
  return r.Keys(j, "", keys);
}

// /labels: each label's var_mean, var_width, ratio_mean and ratio_width.
bool LabelParamsFromJson(Reader& r, json& j, const std::vector<std::string>& label_names,
                         core::LogStatModel* m) {
  if (!r.Keys(j["labels"], "/labels", label_names)) return false;
  for (int label = 0; label < core::kNumLabels; ++label) {
    const std::string path = std::string("/labels/") + LabelName(label);
    const json& l = j["labels"][LabelName(label)];
    core::LogStatParams& p = m->labels[label];
    if (!r.Keys(l, path, {"var_mean", "var_width", "ratio_mean", "ratio_width"}) ||
        !r.Number(l["var_mean"], path + "/var_mean", false, &p.var_mean) ||
        !r.Number(l["var_width"], path + "/var_width", true, &p.var_width) ||
        !r.Number(l["ratio_mean"], path + "/ratio_mean", false, &p.ratio_mean) ||
        !r.Number(l["ratio_width"], path + "/ratio_width", true, &p.ratio_width)) {
      return false;
    }
  }
  return true;
}

// Δ, the floors, ν, τ and use_context (ν > 1 with context).
bool ScalarsFromJson(Reader& r, json& j, core::LogStatModel* m) {
  if (!r.Number(j["box_width_k"], "/box_width_k", true, &m->box_width) ||
      !r.Number(j["variance_floor_k2"], "/variance_floor_k2", true, &m->variance_floor_k2) ||
      !r.Number(j["roughness_floor_k"], "/roughness_floor_k", true, &m->roughness_floor_k) ||
      !r.Number(j["tail_dof"], "/tail_dof", true, &m->tail_dof) ||
      !r.Number(j["posterior_temperature"], "/posterior_temperature", true,
                &m->posterior_temperature) ||
      !r.Bool(j["use_context"], "/use_context", &m->use_context)) {
    return false;
  }
  if (m->use_context && !(m->tail_dof > 1.0)) {
    return r.Fail("/tail_dof",
                  "must be > 1 with use_context (the context factors' Z is finite "
                  "only for ν > 1; got " +
                      Reader::Shown(j["tail_dof"]) + ")");
  }
  return true;
}

// /context_features (this build's features in order) and /context_used
// into the model's context mask.
bool ContextFeaturesFromJson(Reader& r, json& j, core::LogStatModel* m) {
  const json& features = j["context_features"];
  if (!r.Array(features, "/context_features", core::kNumContextFeatures,
               "feature names (this build's: " + FeatureList() + ")")) {
    return false;
  }
  for (int k = 0; k < core::kNumContextFeatures; ++k) {
    const json& name = features[static_cast<std::size_t>(k)];
    if (!name.is_string() || name.get<std::string>() != FeatureName(k)) {
      return r.Fail("/context_features/" + std::to_string(k),
                    "must be \"" + std::string(FeatureName(k)) + "\" (got " + Reader::Shown(name) +
                        "; the file must list this build's features in order: " + FeatureList() +
                        ")");
    }
  }
  const json& used = j["context_used"];
  if (!used.is_array()) {
    return r.Fail("/context_used", "must be an array of feature names from /context_features");
  }
  m->context_mask = 0u;
  for (std::size_t i = 0; i < used.size(); ++i) {
    int found = -1;
    for (int k = 0; k < core::kNumContextFeatures; ++k) {
      if (used[i].is_string() && used[i].get<std::string>() == FeatureName(k)) found = k;
    }
    if (found < 0 || ((m->context_mask >> found) & 1u)) {
      return r.Fail("/context_used/" + std::to_string(i),
                    (found < 0 ? "must be a feature name" : "names a feature twice") +
                        std::string(" (got ") + Reader::Shown(used[i]) +
                        "; allowed: " + FeatureList() + ")");
    }
    m->context_mask |= 1u << found;
  }
  return true;
}

// /context per label and the open mixture (false without context; its
// weight in (0, 1)).
bool ContextLawsFromJson(Reader& r, json& j, const std::vector<std::string>& label_names,
                         core::LogStatModel* m) {
  if (!r.Keys(j["context"], "/context", label_names)) return false;
  for (int label = 0; label < core::kNumLabels; ++label) {
    if (!r.ContextArray(j["context"][LabelName(label)], std::string("/context/") + LabelName(label),
                        &m->context[label])) {
      return false;
    }
  }
  if (!r.Bool(j["open_mixture"], "/open_mixture", &m->open_mixture) ||
      !r.Number(j["open_second_weight"], "/open_second_weight", true, &m->open_second_weight) ||
      !r.ContextArray(j["open_second"], "/open_second", &m->open_second)) {
    return false;
  }
  if (m->open_mixture && !m->use_context) {
    return r.Fail("/open_mixture",
                  "must be false when use_context is false (the mixture is "
                  "a law of the context features)");
  }
  if (m->open_mixture && !(m->open_second_weight < 1.0)) {
    return r.Fail("/open_second_weight", "must be in (0, 1) with open_mixture (got " +
                                             Reader::Shown(j["open_second_weight"]) + ")");
  }
  return true;
}

}  // namespace

bool LabelModelFromJson(const std::string& text, const std::string& source,
                        core::LogStatModel* model, std::string* error) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    *error = source + ": not valid JSON: " + e.what();
    return false;
  }
  Reader r(source, error);
  if (!CheckModelFields(r, j)) return false;
  core::LogStatModel m;
  if (j.contains("forest") && !ForestFromJson(r, j["forest"], &m.forest)) return false;
  if (!j["provenance"].is_string() || j["provenance"].get<std::string>().empty()) {
    return r.Fail("/provenance", "must be a non-empty string saying how the model was obtained");
  }
  m.provenance = j["provenance"].get<std::string>();
  std::vector<std::string> label_names;
  for (int label = 0; label < core::kNumLabels; ++label) label_names.push_back(LabelName(label));
  if (!LabelParamsFromJson(r, j, label_names, &m) || !ScalarsFromJson(r, j, &m) ||
      !ContextFeaturesFromJson(r, j, &m) || !ContextLawsFromJson(r, j, label_names, &m)) {
    return false;
  }
  // The fields are checked one by one above; the model's own rule set as well.
  std::string why;
  if (!m.IsValid(&why)) return r.Fail("", why);
  *model = std::move(m);
  return true;
}

bool LoadLabelModel(const fs::path& file, core::LogStatModel* model, std::string* error) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    *error = file.string() + ": cannot open the label model file";
    return false;
  }
  std::ostringstream text;
  text << in.rdbuf();
  return LabelModelFromJson(text.str(), file.string(), model, error);
}

const std::string& DefaultLabelModelText() {
  static const std::string text = [] {
    std::string joined;
    for (const char* piece : kDefaultLabelModelJsonPieces) joined += piece;
    return joined;
  }();
  return text;
}

const core::LogStatModel& DefaultLabelModel() {
  static const core::LogStatModel model = [] {
    core::LogStatModel m;
    std::string error;
    if (!LabelModelFromJson(DefaultLabelModelText(), "built-in models/label_model.json", &m,
                            &error)) {
      throw std::runtime_error(error);
    }
    return m;
  }();
  return model;
}

std::string LabelModelDigest(const core::LogStatModel& model) {
  return HashHex(LabelModelToJson(model));
}

bool ChooseLabelModel(const std::string& file, LabelModelChoice* choice, std::string* error) {
  if (file.empty()) {
    try {
      choice->model = DefaultLabelModel();
    } catch (const std::exception& e) {
      *error = e.what();
      return false;
    }
    choice->file = "default";
    return true;
  }
  if (!LoadLabelModel(file, &choice->model, error)) return false;
  choice->file = file;
  return true;
}

json LabelModelRecord(const core::LogStatModel& model, const std::string& file) {
  return json{
      {"file", file}, {"provenance", model.provenance}, {"digest", LabelModelDigest(model)}};
}

}  // namespace thermo::scenarios
