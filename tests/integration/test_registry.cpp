// The plugin registry: loading, listing, and refusing broken libraries without stopping the rest.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "percept/runtime/registry.hpp"

namespace percept {
namespace {

using ::testing::HasSubstr;

const LoadProblem* problem_for(const Registry& r, const std::string& file) {
  for (const auto& p : r.problems())
    if (p.path.filename() == file) return &p;
  return nullptr;
}

TEST(Registry, LoadsEveryPluginOfADirectoryWithItsManifest) {
  Registry r;
  r.load_from({PERCEPT_PLUGIN_DIR});
  EXPECT_TRUE(r.problems().empty());
  const RegisteredNode* throttle = r.find("throttle");
  ASSERT_NE(throttle, nullptr);
  EXPECT_EQ(throttle->library->name, "percept_io");
  EXPECT_EQ(throttle->library->path.filename(), "libpercept_io.so");
  EXPECT_EQ(throttle->factory->contract.find_param("period")->unit, "s");
  for (const char* type : {"csv_sink", "jsonl_sink", "tee", "synthetic_source"}) EXPECT_NE(r.find(type), nullptr) << type;
}

TEST(Registry, RefusesAnAbiMismatchNamingTheFileAndBothVersions) {
  Registry r;
  r.load_from({PERCEPT_BROKEN_PLUGIN_DIR});
  const LoadProblem* p = problem_for(r, "libpercept_bad_abi.so");
  ASSERT_NE(p, nullptr);
  EXPECT_THAT(p->reason, HasSubstr(std::to_string(PERCEPT_ABI_VERSION + 998)));
  EXPECT_THAT(p->reason, HasSubstr("this runtime has ABI version " + std::to_string(PERCEPT_ABI_VERSION)));
}

TEST(Registry, RefusesALibraryWithoutTheManifestEntry) {
  Registry r;
  r.load_from({PERCEPT_BROKEN_PLUGIN_DIR});
  const LoadProblem* p = problem_for(r, "libpercept_no_entry.so");
  ASSERT_NE(p, nullptr);
  EXPECT_THAT(p->reason, HasSubstr("has no entry 'percept_plugin_manifest'"));
}

TEST(Registry, RefusesADuplicateNodeTypeNamingTheLibraryThatHasIt) {
  Registry r;
  r.load_from({PERCEPT_TEST_PLUGIN_DIR, PERCEPT_BROKEN_PLUGIN_DIR});
  const LoadProblem* p = problem_for(r, "libpercept_duplicate.so");
  ASSERT_NE(p, nullptr);
  EXPECT_THAT(p->reason, HasSubstr("node type 'number_source' is already provided by library 'percept_testnodes'"));
  EXPECT_EQ(r.find("number_source")->library->name, "percept_testnodes") << "the first library keeps its node";
}

TEST(Registry, OneBrokenLibraryDoesNotStopTheOthers) {
  Registry r;
  r.load_from({PERCEPT_PLUGIN_DIR, PERCEPT_TEST_PLUGIN_DIR, PERCEPT_BROKEN_PLUGIN_DIR});
  EXPECT_EQ(r.problems().size(), 3u) << "bad ABI, duplicate and no entry";
  EXPECT_NE(r.find("throttle"), nullptr);
  EXPECT_NE(r.find("accumulate"), nullptr);
}

// A default its own declaration refuses would reach open() unchecked: the node is refused at
// registration, naming the node type, the parameter and why.
TEST(Registry, RefusesANodeWhoseDefaultBreaksItsOwnRange) {
  Registry r;
  const NodeContract contract = NodeContract("bad_default", "declares a period of 0 s that must be > 0")
                                    .param(ParamSpec::real("period", "").defaults_to(0.0).greater_than(0).in_unit("s"));
  try {
    r.add(NodeFactory{contract, [] { return std::unique_ptr<Node>(); }});
    FAIL() << "a default outside its range was registered";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("node type 'bad_default' declares a default for parameter 'period'"));
    EXPECT_THAT(e.what(), HasSubstr("value 0 is out of range: expected a number > 0 (s)"));
  }
  EXPECT_EQ(r.find("bad_default"), nullptr);
}

TEST(Registry, MissingFileIsReportedWithTheLoaderMessage) {
  Registry r;
  EXPECT_FALSE(r.load_library("/nonexistent/libpercept_nothing.so"));
  ASSERT_EQ(r.problems().size(), 1u);
  EXPECT_THAT(r.problems()[0].reason, HasSubstr("cannot be loaded"));
}

TEST(Registry, LoadingTheSameLibraryTwiceIsHarmless) {
  Registry once, twice;
  once.load_from({PERCEPT_PLUGIN_DIR});
  twice.load_from({PERCEPT_PLUGIN_DIR, PERCEPT_PLUGIN_DIR});
  EXPECT_TRUE(twice.problems().empty());
  EXPECT_EQ(twice.libraries().size(), once.libraries().size());
  EXPECT_EQ(twice.node_types(), once.node_types());
}

TEST(Registry, AnUnknownTypeNamesTheLibrariesSkippedForTheirName) {
  // A real plugin copied under a name without the libpercept_ prefix: it is not loaded, and the
  // "unknown node type" fix says which file was passed over and why.
  const auto dir = std::filesystem::temp_directory_path() / ("percept_skipped_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(std::filesystem::path(PERCEPT_PLUGIN_DIR) / "libpercept_io.so", dir / "libio_renamed.so",
                             std::filesystem::copy_options::overwrite_existing);
  Registry r;
  r.load_from({dir});
  EXPECT_EQ(r.find("throttle"), nullptr);
  EXPECT_TRUE(r.problems().empty());
  EXPECT_THAT(r.unknown_type_fix(), HasSubstr((dir / "libio_renamed.so").string()));
  EXPECT_THAT(r.unknown_type_fix(), HasSubstr("starts with libpercept_"));
  std::filesystem::remove_all(dir);
}

TEST(Registry, DefaultSearchPathIncludesThePluginPathVariable) {
  setenv("PERCEPT_PLUGIN_PATH", "/a/b:/c/d", 1);
  auto dirs = Registry::default_search_path();
  unsetenv("PERCEPT_PLUGIN_PATH");
  ASSERT_GE(dirs.size(), 2u);
  EXPECT_EQ(dirs[dirs.size() - 2], "/a/b");
  EXPECT_EQ(dirs.back(), "/c/d");
}

}  // namespace
}  // namespace percept
