// `thermo fit TRAIN_SUITE EVAL_SUITE --out OUT`: fits the
// labeling's α's and Δ (core/label_fit.h) on the matched detected windows of
// the training suite (scenarios/training.h), for the Table II energy forms and
// for the extended damaged energy (DamagedEnergyForm::kWithClosedTerms), and
// evaluates on the disjoint evaluation suite (the dev suite regression.yaml
// when a choice follows from the numbers) the paper configuration, Table II
// robust and both fits: accuracy, confusion, log loss. It also fits the
// normalised-statistics model of core/label_model.h (the robust default),
// calibrates its posteriors (τ by cross-validation by room on the training
// windows), evaluates it and the built-in default model (models/label_model.json;
// accuracy, log loss, expected calibration error), writes the model as
// OUT/label_model.json (schema thermo-label-model/1, label_model_file.h: copy
// it to models/label_model.json to make it the default, or pass it to
// `--model`) and a Table III analog for a few test windows. The matched windows of each suite
// are kept in OUT/windows_{train,test}.json and reused by a later run into
// the same OUT while the suite file and the pipeline identity (options,
// software version, build) are unchanged. The training suite must have
// role `train` (exit 2 otherwise); both roles are written to fit.json
// (train_role, test_role) and label the evaluation tables of fit.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "thermo/core/label_fit.h"
#include "thermo/scenarios/training.h"

namespace thermo::scenarios {

// The context features of the default model, chosen on the training windows
// only (forward selection by 5-fold cross-validation by room,
// tools/analysis/feature_selection.py --mixture; core/README.md).
constexpr unsigned kDefaultContextMask =
    (1u << core::kGlassDipFraction) | (1u << core::kSashLean) | (1u << core::kEdgeFineRoughness) |
    (1u << core::kBelowCooling) | (1u << core::kColdness) | (1u << core::kFill);

struct FitCommandOptions {
  unsigned threads = 0;    // rooms and fitting threads; 0 = all cores; results do not depend on it
  int fit_samples = 2048;  // Sobol' points per window for log Z while fitting
  std::uint64_t seed = 0;  // Sobol' scrambling of the fit
  bool verbose = true;     // progress lines on stderr
  // Simulated rooms shared with `thermo suite --sim-cache` (TrainingOptions::sim_cache).
  std::filesystem::path sim_cache;
  // The default model's context features (bit k = core::ContextFeature k) and
  // whether its open label is a two-component mixture.
  unsigned context_mask = kDefaultContextMask;
  bool open_mixture = true;
  // Folds by room of the posterior temperature's out-of-fold calibration on
  // the training windows (core::FitPosteriorTemperature); < 2: τ = 1.
  int calibration_folds = 5;
};

// The report of one fit run as JSON (written to OUT/fit.json) and its
// markdown rendering (OUT/fit.md). Exposed for tests.
nlohmann::json FitReportJson(
    const TrainingSet& train, const TrainingSet& test,
    const std::vector<std::pair<std::string, core::LabelFitResult>>& fits,
    const std::vector<std::pair<std::string, core::LabelEvaluation>>& test_evaluations,
    const std::vector<std::pair<std::string, core::LabelEvaluation>>& train_evaluations);
std::string FitReportMarkdown(const nlohmann::json& report);

// The saved windows of one suite, OUT/windows_{train,test}.json (schema
// thermo-labelwindows/4): every matched window as the pipeline handed it to
// labeling (points in frame D, temperatures in °C, true label) and the
// per-room counts, with the suite file's text and the pipeline identity
// (TrainingPipelineIdentity) that produced them. Written before fitting;
// LoadTrainingSet reads such a file back and is false (and *set unchanged)
// when it is absent, malformed, or holds another suite text or pipeline
// identity, so that a changed suite, option or build extracts the windows
// again. Exposed for tests.
nlohmann::json TrainingSetJson(const TrainingSet& set, const std::string& suite_text,
                               const std::string& pipeline);
bool LoadTrainingSet(const std::filesystem::path& file, const std::string& suite_text,
                     const std::string& pipeline, TrainingSet* set);

// Runs the whole command; OUT is a folder (created; generated room files go to
// OUT/generated/{train,test}). Returns 0 on success, 2 for bad input (suite
// files that do not load, a training suite whose role is not train, no usable
// windows), 1 when the fit fails; errors go
// to stderr as "thermo: error: …".
int FitCommand(const std::string& train_suite, const std::string& test_suite,
               const std::string& out, const FitCommandOptions& options);
int FitCommand(const std::string& train_suite, const std::string& test_suite,
               const std::string& out);

}  // namespace thermo::scenarios
