// Fuzz-style robustness test of the scenario parser: seeded mutations of
// every hand-written room (deleted, duplicated and swapped lines, swapped
// types, huge numbers, NaN, truncation, random bytes, binary garbage). The
// parser must never crash or throw, must explain every rejection with the
// file name, and every mutated room it accepts must pass ValidateRoom and
// survive a write/read round trip.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>

#include "thermo/scenarios/generator.h"
#include "thermo/scenarios/scenario.h"

namespace thermo::scenarios {
namespace {

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string Join(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

// Replaces the number starting at a random digit of `line` by `replacement`.
std::string ReplaceNumber(const std::string& line, PortableRng* rng,
                          const std::string& replacement) {
  std::vector<std::size_t> starts;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (std::isdigit(static_cast<unsigned char>(line[i])) &&
        (i == 0 || !std::isalnum(static_cast<unsigned char>(line[i - 1]))) &&
        line[i - (i ? 1 : 0)] != '_')
      starts.push_back(i);
  }
  if (starts.empty()) return line;
  const std::size_t a =
      starts[static_cast<std::size_t>(rng->Int(0, static_cast<int>(starts.size()) - 1))];
  std::size_t b = a;
  while (b < line.size() && (std::isdigit(static_cast<unsigned char>(line[b])) || line[b] == '.' ||
                             line[b] == '-' || line[b] == 'e'))
    ++b;
  return line.substr(0, a) + replacement + line.substr(b);
}

std::string Mutate(const std::string& text, PortableRng* rng) {
  std::vector<std::string> lines = Lines(text);
  if (lines.empty()) lines.push_back("");
  const int n = static_cast<int>(lines.size());
  const int line = rng->Int(0, n - 1);
  static const std::vector<std::string> kValues = {
      "1e308", "-1e308", "1e400",  ".nan",   "nan",    ".inf",
      "-.inf", "0",      "-0",     "-1",     "1e-320", "99999999999999999999999",
      "\"3\"", "abc",    "[1, 2]", "{a: 1}", "~",      "true",
      "",      "[]",     "0x10"};
  switch (rng->Int(0, 11)) {
    case 0:  // delete a line
      lines.erase(lines.begin() + line);
      if (lines.empty()) return "";
      break;
    case 1:  // duplicate a line
      lines.insert(lines.begin() + line, lines[static_cast<std::size_t>(line)]);
      break;
    case 2:  // swap two lines
      std::swap(lines[static_cast<std::size_t>(line)],
                lines[static_cast<std::size_t>(rng->Int(0, n - 1))]);
      break;
    case 3:
    case 4:
    case 5:  // replace a number by another value or type
      lines[static_cast<std::size_t>(line)] = ReplaceNumber(
          lines[static_cast<std::size_t>(line)], rng,
          kValues[static_cast<std::size_t>(rng->Int(0, static_cast<int>(kValues.size()) - 1))]);
      break;
    case 6: {  // change one character
      std::string& l = lines[static_cast<std::size_t>(line)];
      if (!l.empty())
        l[static_cast<std::size_t>(rng->Int(0, static_cast<int>(l.size()) - 1))] =
            static_cast<char>(rng->Int(32, 126));
      break;
    }
    case 7: {  // truncate the text
      const std::string joined = Join(lines);
      return joined.substr(0,
                           static_cast<std::size_t>(rng->Int(0, static_cast<int>(joined.size()))));
    }
    case 8: {  // random bytes inserted
      std::string& l = lines[static_cast<std::size_t>(line)];
      const int count = rng->Int(1, 8);
      for (int i = 0; i < count; ++i) l.insert(l.begin(), static_cast<char>(rng->Int(0, 255)));
      break;
    }
    case 9:  // re-indent a line
      lines[static_cast<std::size_t>(line)] =
          std::string(static_cast<std::size_t>(rng->Int(0, 6)), ' ') +
          lines[static_cast<std::size_t>(line)];
      break;
    case 10: {  // binary garbage instead of the file
      std::string garbage(static_cast<std::size_t>(rng->Int(0, 300)), '\0');
      for (char& c : garbage) c = static_cast<char>(rng->Int(0, 255));
      return garbage;
    }
    default: {  // a number scaled to nonsense
      lines[static_cast<std::size_t>(line)] = ReplaceNumber(
          lines[static_cast<std::size_t>(line)], rng, std::to_string(rng->Int(-100000, 100000)));
      break;
    }
  }
  return Join(lines);
}

TEST(ScenarioFuzzTest, MutatedRoomsNeverCrashAndAreNeverAcceptedInvalid) {
  std::vector<std::string> sources;
  const std::filesystem::path dir = std::filesystem::path(THERMO_SOURCE_DIR) / "scenarios/rooms";
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    std::ifstream in(entry.path());
    std::ostringstream s;
    s << in.rdbuf();
    sources.push_back(s.str());
  }
  std::sort(sources.begin(), sources.end());  // directory order is not stable
  ASSERT_GE(sources.size(), 14u);
  PortableRng rng(20261213);
  int accepted = 0, rejected = 0;
  for (int i = 0; i < 4000; ++i) {
    std::string text = sources[static_cast<std::size_t>(i) % sources.size()];
    const int rounds = rng.Int(1, 3);
    for (int r = 0; r < rounds; ++r) text = Mutate(text, &rng);
    sim::RoomSpec spec;
    std::string error;
    bool ok = false;
    ASSERT_NO_THROW(ok = ParseScenario(text, "fuzz.yaml", &spec, &error)) << text;
    if (ok) {
      ++accepted;
      ASSERT_TRUE(ValidateRoom(spec, &error)) << error << "\n" << text;
      sim::RoomSpec back;
      ASSERT_TRUE(ParseScenario(ScenarioToYaml(spec), "rt.yaml", &back, &error)) << error;
      ASSERT_EQ(ScenarioToYaml(back), ScenarioToYaml(spec));
    } else {
      ++rejected;
      ASSERT_EQ(error.rfind("fuzz.yaml", 0), 0u) << error;
    }
  }
  // Both outcomes occur: mutations of comments and harmless values pass.
  EXPECT_GT(accepted, 100);
  EXPECT_GT(rejected, 1000);
  std::cout << "accepted " << accepted << ", rejected " << rejected << "\n";
}

TEST(ScenarioFuzzTest, PathologicalInputsAreRefusedQuickly) {
  sim::RoomSpec spec;
  std::string error;
  // Deep nesting (yaml-cpp's recursion guard), thousands of windows, a huge file.
  EXPECT_FALSE(
      ParseScenario(std::string(5000, '[') + std::string(5000, ']'), "deep.yaml", &spec, &error));
  EXPECT_EQ(error.rfind("deep.yaml:", 0), 0u) << error;
  std::string many =
      "schema: thermo-scenario/1\nname: many\nroom: {size: [5, 4, 3]}\n"
      "climate: {indoor_c: 20, outdoor_c: 0}\nstations: [{position: [2, 2, 1]}]\nwindows:\n";
  for (int i = 0; i < 5000; ++i) many += "  - {wall: south, size: [0.3, 0.3]}\n";
  EXPECT_FALSE(ParseScenario(many, "many.yaml", &spec, &error));
  EXPECT_NE(error.find("at most 64 windows"), std::string::npos) << error;
  EXPECT_FALSE(ParseScenario(std::string(5u << 20, ' '), "big.yaml", &spec, &error));
  EXPECT_NE(error.find("larger than 4 MiB"), std::string::npos) << error;
  // Aliases are fine when they resolve to valid values.
  const std::string alias =
      "schema: thermo-scenario/1\nname: alias\nroom: {size: &s [5, 4, 3]}\n"
      "climate: {indoor_c: 20, outdoor_c: 0}\nstations: [{position: [2, 2, 1]}]\n"
      "objects: [{kind: box, center: [1, 1, 0.5], size: [0.5, 0.5, 1]}, {kind: box, center: [4, 3, "
      "0.5], size: *s}]\n";
  EXPECT_FALSE(ParseScenario(alias, "alias.yaml", &spec, &error));
  EXPECT_NE(error.find("'objects[1].center'"), std::string::npos) << error;
}

}  // namespace
}  // namespace thermo::scenarios
