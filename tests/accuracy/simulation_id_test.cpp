// The simulation id (scenarios/sim_cache.h) keys the --sim-cache entries. It
// must depend on the simulation's sources and toolchain only, never on the
// executable: the `thermo` command and this test binary, two executables of
// one build with different build ids, report the same id, so a cache written
// by one is read by the other and by a later build that changed only the
// pipeline.
#include <gtest/gtest.h>

#include <cctype>
#include <string>

#include "test_util.h"
#include "thermo/hw/version.h"
#include "thermo/scenarios/sim_cache.h"

namespace thermo {
namespace {

using namespace thermo::testing;

// The value of the line "<key> <value>" of `text`, or "".
std::string LineValue(const std::string& text, const std::string& key) {
  const std::size_t at = text.find("\n" + key + " ");
  if (at == std::string::npos) return "";
  const std::size_t begin = at + key.size() + 2;
  return text.substr(begin, text.find('\n', begin) - begin);
}

TEST(SimulationId, IsTheSameForEveryExecutableOfTheBuild) {
  const std::string id = scenarios::SimulationId();
  EXPECT_EQ(id.size(), 64u) << id;
  for (const char c : id) EXPECT_TRUE(std::isxdigit(static_cast<unsigned char>(c))) << id;

  const auto version = RunCommand(std::string(THERMO_EXE) + " --version");
  ASSERT_EQ(version.exit_code, 0) << version.output;
  EXPECT_EQ(version.output.rfind(hw::SoftwareVersion(), 0), 0u) << version.output;
  const std::string thermo_build = LineValue(version.output, "build");
  // Two executables: their build ids differ (both are read from the ELF notes
  // the linker writes), so the equal simulation ids below are not a coincidence.
  ASSERT_FALSE(thermo_build.empty()) << version.output;
  EXPECT_NE(thermo_build, hw::BuildId());
  EXPECT_EQ(LineValue(version.output, "simulation"), id) << version.output;
}

}  // namespace
}  // namespace thermo
