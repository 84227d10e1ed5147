#pragma once
// Where this build's programs, plug-ins and scratch folder are. The absolute paths live in one
// generated file, build*/tests/test_paths.cpp (tests/CMakeLists.txt), not in the test files'
// compile commands: those then name no folder of the checkout, and ccache reuses the test
// objects in a fresh clone elsewhere.
namespace marsadcs::test::paths {
extern const char* const marsadcs_bin;        // the marsadcs program of this build
extern const char* const faultable_bin;       // marsadcs with MPI fault injection ("" without MPI)
extern const char* const source_dir;          // the checkout
extern const char* const test_out;            // scratch folders of the tests
extern const char* const examples_dir;        // the example plug-ins, built
extern const char* const test_plugins_dir;    // the test plug-ins (tests/plugins/), built
}  // namespace marsadcs::test::paths

#define MARSADCS_BIN (::marsadcs::test::paths::marsadcs_bin)
#define MARSADCS_FAULTABLE_BIN (::marsadcs::test::paths::faultable_bin)
#define MARSADCS_SOURCE_DIR (::marsadcs::test::paths::source_dir)
#define MARSADCS_TEST_OUT (::marsadcs::test::paths::test_out)
#define MARSADCS_EXAMPLES_DIR (::marsadcs::test::paths::examples_dir)
#define MARSADCS_TEST_PLUGINS_DIR (::marsadcs::test::paths::test_plugins_dir)
