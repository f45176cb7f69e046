// Tests of `thermo report`'s page over a real one-room suite output
// (tests/scenarios/suites/report.yaml, seconds): every file the page refers to
// exists and nothing is fetched from the network, the room's 3D view and the
// three.js script are in the page once with its licence; the re-created room's
// detection is reported equal to the record's, and a tampered record is
// reported as different; bad inputs give errors naming what to fix.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "thermo/scenarios/report.h"
#include "thermo/scenarios/room_record.h"
#include "thermo/scenarios/suite_runner.h"

// Mesa never frees OSMesa's framebuffer list (a bounded leak inside libOSMesa,
// see sim/README.md); sanitizer builds suppress only that.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }

namespace thermo::scenarios {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string ReadText(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every value of attribute `name` ("src", "href") in the page, in order.
std::vector<std::string> AttributeValues(const std::string& html, const std::string& name) {
  std::vector<std::string> values;
  const std::string key = " " + name + "=\"";
  for (std::size_t at = html.find(key); at != std::string::npos; at = html.find(key, at + 1)) {
    const std::size_t begin = at + key.size(), end = html.find('"', begin);
    if (end == std::string::npos) break;
    values.push_back(html.substr(begin, end - begin));
  }
  return values;
}

class ReportPage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = fs::path(THERMO_BINARY_DIR) / "test_out" / "report_page";
    fs::remove_all(out_);
    SuiteOptions options;
    options.threads = 2;
    options.progress = false;
    json summary;
    std::string error;
    ok_ = RunSuite(fs::path(THERMO_SOURCE_DIR) / "tests/scenarios/suites/report.yaml", out_,
                   options, &summary, &error);
    error_ = error;
  }
  static fs::path out_;
  static bool ok_;
  static std::string error_;
};
fs::path ReportPage::out_;
bool ReportPage::ok_ = false;
std::string ReportPage::error_;

TEST_F(ReportPage, ReferencesOnlyFilesThatExistAndNoNetwork) {
  ASSERT_TRUE(ok_) << error_;
  ReportOptions options;
  options.progress = false;
  options.image_size = 240;
  fs::path page;
  std::string error;
  ASSERT_TRUE(WriteReport(out_, options, &page, &error)) << error;
  const std::string html = ReadText(page);
  const std::vector<std::string> sources = AttributeValues(html, "src");
  // The reliability diagram, the window-statistics plot and the room's three renders.
  ASSERT_EQ(sources.size(), 5u) << html;
  for (const std::string& src : sources) {
    EXPECT_EQ(src.find(':'), std::string::npos) << "not a relative path: " << src;
    EXPECT_TRUE(fs::is_regular_file(out_ / src)) << src << " is referenced but missing";
    EXPECT_GT(fs::file_size(out_ / src), 100u) << src;
  }
  for (const std::string& href : AttributeValues(html, "href")) {
    ASSERT_FALSE(href.empty());
    EXPECT_EQ(href[0], '#') << "only in-page links: " << href;
    EXPECT_NE(html.find("id=\"" + href.substr(1) + "\""), std::string::npos) << href;
  }
  // The embedded three.js viewer script, once, with its licence beside the
  // page (the script's only URL is the XHTML namespace name, not a fetch).
  const std::size_t script = html.find("<!-- view3d-script begin");
  const std::size_t script_end = html.find("<!-- view3d-script end -->");
  ASSERT_NE(script, std::string::npos);
  ASSERT_NE(script_end, std::string::npos);
  EXPECT_EQ(html.find("<!-- view3d-script begin", script + 1), std::string::npos);
  EXPECT_GT(script_end - script, 100000u) << "three.js is not in the page";
  EXPECT_GT(fs::file_size(out_ / "report" / "three.LICENSE"), 500u);
  EXPECT_NE(html.find("<figure class=\"view3d wide\" id=\"view3d-smoke_two_windows\">"),
            std::string::npos);
  const std::string markup = html.substr(0, script) + html.substr(script_end);
  EXPECT_EQ(markup.find("http://"), std::string::npos);
  EXPECT_EQ(markup.find("https://"), std::string::npos);
  EXPECT_EQ(markup.find("<link"), std::string::npos);
  EXPECT_NE(html.find("report/smoke_two_windows_view.png"), std::string::npos);
  EXPECT_NE(html.find("src=\"plots/reliability.png\""), std::string::npos);
  EXPECT_NE(html.find("<h2>Per condition</h2>"), std::string::npos);
  EXPECT_NE(html.find("role: other"), std::string::npos);
  EXPECT_NE(html.find("The re-run detection equals the record's"), std::string::npos);
  EXPECT_NE(html.find("data-images-failed"), std::string::npos);
  // No renders: only the two plots, and the page says so.
  options.renders = "none";
  ASSERT_TRUE(WriteReport(out_, options, &page, &error)) << error;
  const std::string without_renders = ReadText(page);
  EXPECT_EQ(AttributeValues(without_renders, "src").size(), 2u);
  // No view, no script.
  EXPECT_EQ(without_renders.find("<figure class=\"view3d"), std::string::npos);
  EXPECT_EQ(without_renders.find("view3d-script"), std::string::npos);
}

TEST_F(ReportPage, TamperedRecordIsReportedAsDifferent) {
  ASSERT_TRUE(ok_) << error_;
  const fs::path copy = out_.string() + "_tampered";
  fs::remove_all(copy);
  fs::copy(out_, copy, fs::copy_options::recursive);
  fs::remove_all(copy / "report");
  json record;
  std::string error;
  const fs::path file = copy / "rooms" / "smoke_two_windows.json";
  ASSERT_TRUE(ReadJsonFile(file, &record, &error)) << error;
  ASSERT_FALSE(record["result"]["windows"].empty());
  record["result"]["windows"][0]["p_error"] = 0.123;
  std::ofstream(file) << record.dump(2);
  ReportOptions options;
  options.progress = false;
  options.image_size = 128;
  fs::path page;
  ASSERT_TRUE(WriteReport(copy, options, &page, &error)) << error;
  const std::string html = ReadText(page);
  EXPECT_NE(html.find("The re-run detection differs from the record"), std::string::npos);
  EXPECT_NE(html.find("result.windows[0].p_error: 0.123 vs"), std::string::npos);
  // Still rendered (the recorded detection over the re-created cloud).
  EXPECT_TRUE(fs::is_regular_file(copy / "report" / "smoke_two_windows_hist.png"));
  // A missing scenario is said in the page, not an error, and gives no images.
  fs::remove(copy / "scenarios" / "smoke_two_windows.yaml");
  ASSERT_TRUE(WriteReport(copy, options, &page, &error)) << error;
  const std::string without = ReadText(page);
  EXPECT_NE(without.find("No renders: cannot re-create the room"), std::string::npos);
  EXPECT_EQ(AttributeValues(without, "src").size(), 2u);  // the two plots
}

TEST_F(ReportPage, BadInputNamesWhatToFix) {
  ASSERT_TRUE(ok_) << error_;
  fs::path page;
  std::string error;
  EXPECT_FALSE(WriteReport(out_ / "nope", &page, &error));
  EXPECT_NE(error.find("summary.json: not found"), std::string::npos) << error;
  ReportOptions options;
  options.renders = "kitchen";
  EXPECT_FALSE(WriteReport(out_, options, &page, &error));
  EXPECT_NE(error.find("no room named 'kitchen'"), std::string::npos) << error;
  options.renders = "auto";
  options.image_size = 5;
  EXPECT_FALSE(WriteReport(out_, options, &page, &error));
  EXPECT_NE(error.find("image size"), std::string::npos) << error;
}

}  // namespace
}  // namespace thermo::scenarios
