# Helpers shared by every folder: warnings-as-errors per target, the optional
# sanitizer and fuzzing builds, and one-line registration of tests and benchmarks.

# thermo_project_target(<target>): warnings as errors and sanitizers, applied to
# project code only (never to the system libraries it links).
function(thermo_project_target target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
  if(THERMO_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=${THERMO_SANITIZE}
                                             -fno-omit-frame-pointer -fno-sanitize-recover=all)
    target_link_options(${target} PRIVATE -fsanitize=${THERMO_SANITIZE})
  endif()
  # THERMO_FUZZ: coverage instrumentation for libFuzzer plus ASan and UBSan on
  # every project target; the fuzz executables add libFuzzer's main at link
  # time (tests/fuzz/CMakeLists.txt).
  if(THERMO_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                                             -fno-omit-frame-pointer -fno-sanitize-recover=all)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
  endif()
endfunction()

# thermo_library(<name> DEPS <targets...>): a library from <folder>/src/*.cpp with
# its public headers in <folder>/include. DEPS is the complete list of what it
# may use; anything not listed is not on its include or link path.
function(thermo_library name)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
  add_library(${name} STATIC ${sources})
  target_include_directories(${name} PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
                                     PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  thermo_project_target(${name})
endfunction()

# thermo_test(<name> SOURCES <files...> LIBS <targets...> LABELS <labels...>
#             [TIMEOUT s]): one GoogleTest binary registered with ctest.
function(thermo_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
      THERMO_SOURCE_DIR="${PROJECT_SOURCE_DIR}" THERMO_BINARY_DIR="${PROJECT_BINARY_DIR}")
  thermo_project_target(${name})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT})
  # `cmake --build B --target unit_tests` builds what `ctest -L unit` runs
  # (the sanitizer job builds nothing else).
  if("unit" IN_LIST ARG_LABELS)
    if(NOT TARGET unit_tests)
      add_custom_target(unit_tests)
    endif()
    add_dependencies(unit_tests ${name})
  endif()
endfunction()

# thermo_benchmark(<name> SOURCES <files...> LIBS <targets...>)
function(thermo_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
  thermo_project_target(${name})
endfunction()
