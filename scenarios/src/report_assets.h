// The report's 3D viewer assets, embedded at build time by
// cmake/ReportAssets.cmake (generated/report_assets.cpp): the viewer script
// (tools/report_assets/view3d.js bundled with three.js into one classic
// script, no "</script" in it), three.js's licence text and version.
#pragma once

#include <string>

namespace thermo::scenarios {

std::string View3dScript();
std::string ThreeLicence();
std::string ThreeVersion();  // e.g. "0.188.0"

}  // namespace thermo::scenarios
