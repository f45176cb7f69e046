# The report's 3D viewer script: tools/report_assets/view3d.js bundled with
# three.js (npm package `three`, version pinned by tools/report_assets/
# package-lock.json, installed there by `npm ci`, which tools/setup.sh runs)
# by esbuild (tools/report_assets/bundle.js) into one classic script, then embedded with three.js's licence
# into a generated source of thermo_scenarios, so the `thermo` binary writes a
# self-contained page without reading anything at run time.
# thermo_report_assets(<target>): adds the generated source to <target>.
set(THERMO_REPORT_ASSETS_DIR "${PROJECT_SOURCE_DIR}/tools/report_assets"
    CACHE PATH "folder of package.json and node_modules of the report's three.js")

function(thermo_report_assets target)
  set(_src "${THERMO_REPORT_ASSETS_DIR}")
  set(_modules "${_src}/node_modules")
  set(_three "${_modules}/three")
  set(_fix "run tools/setup.sh (installs nodejs and npm, then runs `npm ci` in "
           "tools/report_assets), or `cd ${_src} && npm ci`, then configure again")
  find_program(THERMO_NODE node)
  if(NOT THERMO_NODE)
    message(FATAL_ERROR "thermo report's 3D view: node (nodejs) not found; " ${_fix})
  endif()
  if(NOT EXISTS "${_three}/package.json" OR NOT EXISTS "${_three}/LICENSE"
     OR NOT EXISTS "${_modules}/esbuild/package.json")
    message(FATAL_ERROR "thermo report's 3D view: three.js or esbuild is not installed in "
                        "${_modules}; " ${_fix})
  endif()
  # The installed three.js must be the version the lock file pins.
  file(READ "${_src}/package-lock.json" _lock)
  string(JSON _pinned GET "${_lock}" packages node_modules/three version)
  file(READ "${_three}/package.json" _package)
  string(JSON _installed GET "${_package}" version)
  if(NOT _installed STREQUAL _pinned)
    message(FATAL_ERROR "thermo report's 3D view: ${_three} is three.js ${_installed}, "
                        "package-lock.json pins ${_pinned}; " ${_fix})
  endif()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_src}/package-lock.json"
                                                                  "${_three}/package.json")
  set(_out "${CMAKE_CURRENT_BINARY_DIR}/report_assets")
  set(_bundle "${_out}/view3d_bundle.js")
  set(_licence "${_out}/three.LICENSE")
  set(_cpp "${CMAKE_CURRENT_BINARY_DIR}/generated/report_assets.cpp")
  add_custom_command(
    OUTPUT "${_bundle}" "${_licence}"
    COMMAND "${THERMO_NODE}" "${_src}/bundle.js" "${_bundle}"
    COMMAND ${CMAKE_COMMAND} -E copy "${_three}/LICENSE" "${_licence}"
    DEPENDS "${_src}/view3d.js" "${_src}/bundle.js" "${_src}/package-lock.json" "${_three}/package.json"
            "${_three}/LICENSE" "${_three}/build/three.module.js" "${_three}/build/three.core.js"
            "${_three}/examples/jsm/controls/OrbitControls.js"
    WORKING_DIRECTORY "${_src}"
    COMMENT "Bundling three.js ${_installed} with the report's 3D viewer"
    VERBATIM)
  add_custom_command(
    OUTPUT "${_cpp}"
    COMMAND ${CMAKE_COMMAND} "-DBUNDLE=${_bundle}" "-DLICENCE=${_licence}"
            "-DVERSION=${_installed}" "-DOUT=${_cpp}"
            -P "${PROJECT_SOURCE_DIR}/cmake/EmbedReportAssets.cmake"
    DEPENDS "${_bundle}" "${_licence}" "${PROJECT_SOURCE_DIR}/cmake/EmbedReportAssets.cmake"
    COMMENT "Embedding the report's 3D viewer script"
    VERBATIM)
  target_sources(${target} PRIVATE "${_cpp}")
endfunction()
