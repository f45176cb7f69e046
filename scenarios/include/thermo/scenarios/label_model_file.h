// The robust labeler's model (core::LogStatModel) as a versioned JSON file,
// schema "thermo-label-model/1" (docs/file-formats.md, "Label model"). The
// default model is models/label_model.json of the repository: the build embeds
// its text, and DefaultLabelModel parses it with the same validating reader as
// `--model FILE`, so an installed binary needs no source tree.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "thermo/core/label_model.h"

namespace thermo::scenarios {

inline constexpr const char* kLabelModelSchema = "thermo-label-model/1";

// The model as JSON text (two-space indent, trailing newline). Every number is
// a JSON number in the shortest decimal form that reads back to the same
// double, so LabelModelFromJson(LabelModelToJson(m)) equals m bit for bit.
std::string LabelModelToJson(const core::LogStatModel& model);

// Parses and validates a model: the schema string, every field present and of
// its type, no unknown field, one entry per label and per context feature in
// the build's order, finite numbers, positive widths, Δ, floors and τ, ν > 1
// with context, π in (0, 1) with the open mixture (core::LogStatModel::IsValid).
// `source` names the text in errors ("FILE: /json/path: what is allowed").
bool LabelModelFromJson(const std::string& text, const std::string& source,
                        core::LogStatModel* model, std::string* error);

// Reads and validates the file; *error names the file.
bool LoadLabelModel(const std::filesystem::path& file, core::LogStatModel* model,
                    std::string* error);

// The embedded models/label_model.json, parsed once (thread-safe). Throws
// std::runtime_error with the reader's message if the embedded text is invalid
// (label_model_file_test loads the committed file, so a build with a bad one
// fails its tests).
const core::LogStatModel& DefaultLabelModel();

// The embedded text of models/label_model.json.
const std::string& DefaultLabelModelText();

// 16 hex digits of HashHex over LabelModelToJson(model): changes with every
// number and the provenance (unlike core::HashLogStatModel, which keys cached Z
// and leaves out what Z does not depend on).
std::string LabelModelDigest(const core::LogStatModel& model);

// A model and where it came from, as runs record it: `file` is the path given
// to --model, or "default" for DefaultLabelModel.
struct LabelModelChoice {
  core::LogStatModel model;
  std::string file = "default";
};

// The default model for an empty `file`, else LoadLabelModel(file).
bool ChooseLabelModel(const std::string& file, LabelModelChoice* choice, std::string* error);

// What result.json, room records and summary.json say about the model:
// {"file": FILE or "default", "provenance": …, "digest": LabelModelDigest}.
nlohmann::json LabelModelRecord(const core::LogStatModel& model, const std::string& file);
inline nlohmann::json LabelModelRecord(const LabelModelChoice& choice) {
  return LabelModelRecord(choice.model, choice.file);
}

}  // namespace thermo::scenarios
