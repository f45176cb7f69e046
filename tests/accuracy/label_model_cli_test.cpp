// `thermo run --model FILE` labels with that model and names it in
// result.json: on a one-window closed room, a model whose closed and open
// parameters (and forest votes) are swapped labels the window open where the default labels it
// closed; `thermo score` reads both results; `thermo suite --model` recomputes
// a room scored with another model and names the model in its outputs.
#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "test_util.h"
#include "thermo/scenarios/label_model_file.h"
#include "thermo/scenarios/room_record.h"

namespace thermo {
namespace {

using namespace thermo::testing;

json ReadResult(const fs::path& run) {
  json j;
  std::string error;
  EXPECT_TRUE(scenarios::ReadJsonFile(run / "result.json", &j, &error)) << error;
  return j;
}

TEST(LabelModelCli, ModelFileChangesTheLabels) {
  const fs::path dir = FreshDir("label_model_cli");
  WriteText(dir / "room.yaml", kClosedSingleCoarseRoom);
  const std::string exe = THERMO_EXE;
  const fs::path dataset = dir / "dataset";
  auto result =
      RunCommand(exe + " simulate " + (dir / "room.yaml").string() + " --out " + dataset.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;

  core::LogStatModel swapped = scenarios::DefaultLabelModel();
  std::swap(swapped.labels[0], swapped.labels[1]);
  std::swap(swapped.context[0], swapped.context[1]);
  swapped.open_mixture = false;              // the open label is then one component, closed's
  for (auto& tree : swapped.forest.trees) {  // the forest's votes for closed and open
    for (core::ForestNode& node : tree) std::swap(node.p[0], node.p[1]);
  }
  swapped.provenance = "label_model_cli_test: closed and open swapped";
  const fs::path model = dir / "swapped.json";
  WriteText(model, scenarios::LabelModelToJson(swapped));

  const fs::path by_default = dir / "run_default", by_file = dir / "run_swapped";
  result = RunCommand(exe + " run " + dataset.string() + " --out " + by_default.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  result = RunCommand(exe + " run " + dataset.string() + " --out " + by_file.string() +
                      " --model " + model.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;

  const json a = ReadResult(by_default), b = ReadResult(by_file);
  ASSERT_EQ(a["windows"].size(), 1u) << a.dump(2);
  ASSERT_EQ(b["windows"].size(), 1u) << b.dump(2);
  EXPECT_EQ(a["windows"][0]["label"], "closed");
  EXPECT_EQ(b["windows"][0]["label"], "open");
  EXPECT_TRUE(a["windows"][0]["labeled"].get<bool>());
  EXPECT_EQ(a["label_model"]["file"], "default");
  EXPECT_EQ(a["label_model"]["digest"],
            scenarios::LabelModelDigest(scenarios::DefaultLabelModel()));
  EXPECT_EQ(b["label_model"]["file"], model.string());
  EXPECT_EQ(b["label_model"]["provenance"], swapped.provenance);
  EXPECT_EQ(b["label_model"]["digest"], scenarios::LabelModelDigest(swapped));
  for (const fs::path& run : {by_default, by_file}) {
    result = RunCommand(exe + " score " + dataset.string() + " " + run.string());
    EXPECT_EQ(result.exit_code, 0) << result.output;
  }

  // `thermo suite --model`: the same room as a one-room suite; a second run
  // into the same folder with another model recomputes the room, and the
  // summary and the room record name the model.
  const fs::path suite_out = dir / "suite";
  const std::string suite = SuiteCommand(OneRoomSuite(dir, kClosedSingleCoarseRoom), suite_out);
  result = RunCommand(suite);
  ASSERT_EQ(result.exit_code, 0) << result.output;
  json summary, record;
  std::string error;
  ASSERT_TRUE(scenarios::ReadJsonFile(suite_out / "summary.json", &summary, &error)) << error;
  EXPECT_EQ(summary["label_model"]["file"], "default");
  result = RunCommand(suite + " --model " + model.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("recomputing model_room"), std::string::npos) << result.output;
  ASSERT_TRUE(scenarios::ReadJsonFile(suite_out / "summary.json", &summary, &error)) << error;
  ASSERT_TRUE(scenarios::ReadJsonFile(suite_out / "rooms" / "model_room.json", &record, &error))
      << error;
  EXPECT_EQ(summary["label_model"]["file"], model.string());
  EXPECT_EQ(summary["label_model"]["digest"], scenarios::LabelModelDigest(swapped));
  EXPECT_EQ(record["label_model"]["file"], model.string());
  EXPECT_NE(record["rerun"].get<std::string>().find(" --model " + model.string()),
            std::string::npos)
      << record["rerun"];
  EXPECT_EQ(record["result"]["windows"][0]["label"], "open");
}

}  // namespace
}  // namespace thermo
