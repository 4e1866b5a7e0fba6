// Variants, overrides and variables of YAML pipelines, on tests/pipelines/variants_demo.yaml: each
// test loads the fixture with one request and compares the resulting node specs with what the
// fixture text says they must be.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "percept/runtime/diagnostics.hpp"
#include "percept/runtime/graph.hpp"
#include "percept/runtime/pipeline.hpp"
#include "percept/runtime/registry.hpp"

namespace percept {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Pair;
using ::testing::UnorderedElementsAre;

const std::string kFixture = std::string(PERCEPT_TEST_DATA_DIR) + "/pipelines/variants_demo.yaml";

Registry& PluginRegistry() {
  static Registry* registry = [] {
    auto* r = new Registry();
    r->load_from({PERCEPT_PLUGIN_DIR, PERCEPT_TEST_PLUGIN_DIR});
    return r;
  }();
  return *registry;
}

PipelineRequest Request(const std::string& variant = "") {
  PipelineRequest r;
  r.path = kFixture;
  r.variant = variant;
  return r;
}

// Loads without throwing; a test that expects no problem checks `diag` itself.
struct Loaded {
  Diagnostics diag;
  LoadedPipeline pipeline;
};
Loaded Load(const PipelineRequest& request) {
  Loaded out;
  out.pipeline = load_pipeline(request, out.diag);
  return out;
}

std::vector<std::string> NodeNames(const LoadedPipeline& p) {
  std::vector<std::string> names;
  for (const auto& n : p.nodes) names.push_back(n.name);
  return names;
}

const NodeSpec& Node(const LoadedPipeline& p, const std::string& name) {
  for (const auto& n : p.nodes)
    if (n.name == name) return n;
  static const NodeSpec missing;
  ADD_FAILURE() << "no node '" << name << "'";
  return missing;
}

// name -> text of every scalar parameter of a node.
std::map<std::string, std::string> Params(const NodeSpec& n) {
  std::map<std::string, std::string> out;
  for (const auto& p : n.params) out[p.name] = p.text;
  return out;
}

// port -> "node.port" of every connected input of a node.
std::map<std::string, std::string> Inputs(const NodeSpec& n) {
  std::map<std::string, std::string> out;
  for (const auto& c : n.inputs) out[c.to_port] = c.from_node + "." + c.from_port;
  return out;
}

// Builds the graph of a loaded pipeline; fails the test with every problem when it is not valid.
Graph Build(const LoadedPipeline& p) {
  Diagnostics diag;
  Graph g = build_graph(p.file.name, p.nodes, PluginRegistry(), diag);
  EXPECT_TRUE(diag.empty()) << diag.format();
  return g;
}

TEST(Variants, BaseIsTheUnpatchedPipeline) {
  for (const std::string variant : {"", "base"}) {
    SCOPED_TRACE("variant '" + variant + "'");
    Loaded l = Load(Request(variant));
    ASSERT_TRUE(l.diag.empty()) << l.diag.format();
    EXPECT_THAT(NodeNames(l.pipeline), ElementsAre("src", "other", "scale", "both", "sink"));
    EXPECT_EQ(Node(l.pipeline, "scale").type, "jitter");
    EXPECT_THAT(Params(Node(l.pipeline, "scale")), UnorderedElementsAre(Pair("factor", "2"), Pair("max_pause_us", "0")));
    EXPECT_THAT(Inputs(Node(l.pipeline, "both")), UnorderedElementsAre(Pair("a", "scale.out"), Pair("b", "other.out")));
    Graph g = Build(l.pipeline);
    EXPECT_EQ(g.nodes.size(), 5u);
  }
}

TEST(Variants, PatchMergesParametersIntoTheNode) {
  Loaded l = Load(Request("triple"));
  ASSERT_TRUE(l.diag.empty()) << l.diag.format();
  const NodeSpec& scale = Node(l.pipeline, "scale");
  EXPECT_EQ(scale.type, "jitter");
  // factor patched; max_pause_us and the input kept from the base.
  EXPECT_THAT(Params(scale), UnorderedElementsAre(Pair("factor", "3"), Pair("max_pause_us", "0")));
  EXPECT_THAT(Inputs(scale), UnorderedElementsAre(Pair("in", "src.out")));
  EXPECT_THAT(NodeNames(l.pipeline), ElementsAre("src", "other", "scale", "both", "sink"));
  Graph g = Build(l.pipeline);
  ASSERT_GE(g.find("scale"), 0);
  EXPECT_DOUBLE_EQ(g.nodes[static_cast<std::size_t>(g.find("scale"))].params.get<double>("factor"), 3.0);
}

TEST(Variants, TypeReplacementReplacesTheParameters) {
  Loaded l = Load(Request("throttled"));
  ASSERT_TRUE(l.diag.empty()) << l.diag.format();
  const NodeSpec& scale = Node(l.pipeline, "scale");
  EXPECT_EQ(scale.type, "throttle");
  // jitter's factor and max_pause_us are gone (a throttle would reject them); the input stays.
  EXPECT_THAT(Params(scale), UnorderedElementsAre(Pair("period", "0.5")));
  EXPECT_THAT(Inputs(scale), UnorderedElementsAre(Pair("in", "src.out")));
  Graph g = Build(l.pipeline);
  ASSERT_GE(g.find("scale"), 0);
  EXPECT_EQ(g.nodes[static_cast<std::size_t>(g.find("scale"))].contract().type(), "throttle");
}

TEST(Variants, PatchRewiresInputs) {
  Loaded l = Load(Request("swapped"));
  ASSERT_TRUE(l.diag.empty()) << l.diag.format();
  EXPECT_THAT(Inputs(Node(l.pipeline, "both")), UnorderedElementsAre(Pair("a", "other.out"), Pair("b", "src.out")));
  Build(l.pipeline);
}

TEST(Variants, PatchAddsANode) {
  Loaded l = Load(Request("extra"));
  ASSERT_TRUE(l.diag.empty()) << l.diag.format();
  EXPECT_THAT(NodeNames(l.pipeline), ElementsAre("src", "other", "scale", "both", "sink", "json"));
  const NodeSpec& json = Node(l.pipeline, "json");
  EXPECT_EQ(json.type, "jsonl_sink");
  EXPECT_THAT(Inputs(json), UnorderedElementsAre(Pair("in", "both.out")));
  EXPECT_THAT(Params(json), UnorderedElementsAre(Pair("path", "out/variants_demo/pairs.jsonl")));
  Graph g = Build(l.pipeline);
  EXPECT_EQ(g.nodes.size(), 6u);
}

TEST(Variants, PatchRemovesANode) {
  Loaded l = Load(Request("no_other"));
  ASSERT_TRUE(l.diag.empty()) << l.diag.format();
  EXPECT_THAT(NodeNames(l.pipeline), ElementsAre("src", "scale", "both", "sink"));
  EXPECT_THAT(Inputs(Node(l.pipeline, "both")), UnorderedElementsAre(Pair("a", "scale.out")));
  Graph g = Build(l.pipeline);
  EXPECT_EQ(g.nodes.size(), 4u);
}

TEST(Variants, RemovedNodeStillReadFromIsAGraphError) {
  Loaded l = Load(Request("orphan"));
  ASSERT_TRUE(l.diag.empty()) << l.diag.format();
  Diagnostics diag;
  build_graph(l.pipeline.file.name, l.pipeline.nodes, PluginRegistry(), diag);
  ASSERT_EQ(diag.size(), 1u) << diag.format();
  EXPECT_THAT(diag.items().front().message, HasSubstr("input 'b' of node 'both' (pair) connects to unknown node 'other'"));
}

TEST(Variants, NullInputDisconnects) {
  Loaded l = Load(Request("alone"));
  ASSERT_TRUE(l.diag.empty()) << l.diag.format();
  EXPECT_THAT(NodeNames(l.pipeline), ElementsAre("src", "other", "scale", "both", "sink"));
  EXPECT_THAT(Inputs(Node(l.pipeline, "both")), UnorderedElementsAre(Pair("a", "scale.out")));
  Graph g = Build(l.pipeline);
  ASSERT_GE(g.find("both"), 0);
  const GraphNode& both = g.nodes[static_cast<std::size_t>(g.find("both"))];
  ASSERT_EQ(both.inputs.size(), 2u);
  EXPECT_TRUE(both.inputs[0].has_value());
  EXPECT_FALSE(both.inputs[1].has_value()) << "input b is still connected";
}

TEST(Variants, CombinedVariantsApplyInOrder) {
  // quadruple sets factor 4 and max_pause_us 10; triple sets factor 3 only.
  Loaded ab = Load(Request("triple+quadruple"));
  ASSERT_TRUE(ab.diag.empty()) << ab.diag.format();
  EXPECT_THAT(Params(Node(ab.pipeline, "scale")), UnorderedElementsAre(Pair("factor", "4"), Pair("max_pause_us", "10")));
  Loaded ba = Load(Request("quadruple+triple"));
  ASSERT_TRUE(ba.diag.empty()) << ba.diag.format();
  EXPECT_THAT(Params(Node(ba.pipeline, "scale")), UnorderedElementsAre(Pair("factor", "3"), Pair("max_pause_us", "10")));
  // Patches of different nodes combine.
  Loaded both = Load(Request("triple+no_other+extra"));
  ASSERT_TRUE(both.diag.empty()) << both.diag.format();
  EXPECT_THAT(NodeNames(both.pipeline), ElementsAre("src", "scale", "both", "sink", "json"));
  EXPECT_EQ(Params(Node(both.pipeline, "scale")).at("factor"), "3");
  Build(both.pipeline);
}

TEST(Variants, UnknownVariantListsTheKnownOnes) {
  Loaded l = Load(Request("triple+fast"));
  ASSERT_EQ(l.diag.size(), 1u) << l.diag.format();
  const Diagnostic& d = l.diag.items().front();
  EXPECT_THAT(d.message, HasSubstr("unknown variant 'fast'"));
  EXPECT_EQ(d.fix, "variants of this pipeline: base, triple, quadruple, throttled, swapped, alone, extra, no_other, orphan");
  EXPECT_EQ(d.where.file, kFixture);
  // The known part of the combination was still applied.
  EXPECT_EQ(Params(Node(l.pipeline, "scale")).at("factor"), "3");
  EXPECT_THROW(load_pipeline(Request("fast")), InvalidPipeline);
}

TEST(Variants, HeaderListsVariantsWithDocsAndPatchedNodes) {
  PipelineFile f = read_pipeline_header(kFixture);
  EXPECT_EQ(f.name, "variants_demo");
  EXPECT_EQ(f.doc, "two number sources paired, for the variant tests");
  EXPECT_THAT(f.defaults, UnorderedElementsAre(Pair("period", "0.5"), Pair("factor", "2")));
  std::vector<std::string> names, docs;
  std::vector<std::vector<std::string>> patched;
  for (const auto& v : f.variants) {
    names.push_back(v.name);
    docs.push_back(v.doc);
    patched.push_back(v.patched_nodes);
  }
  EXPECT_THAT(names, ElementsAre("triple", "quadruple", "throttled", "swapped", "alone", "extra", "no_other", "orphan"));
  EXPECT_THAT(docs, ElementsAre("scale by three", "scale by four, with pauses", "a throttle instead of the scaler",
                                "the pair reads the other source first", "the pair without its optional input", "a second sink",
                                "drop the second source", "drop the second source but keep reading it"));
  using V = std::vector<std::string>;
  EXPECT_THAT(patched, ElementsAre(V{"scale"}, V{"scale"}, V{"scale"}, V{"both"}, V{"both"}, V{"json"}, V{"other", "both"}, V{"other"}));
  // The line of the variant's key: `  triple:` is line 26 of the fixture, column 3.
  ASSERT_FALSE(f.variants.empty());
  EXPECT_EQ(f.variants.front().where.line, 26);
  EXPECT_EQ(f.variants.front().where.column, 3);
}

TEST(Variants, SetOverridesOneParameterOfOneNode) {
  PipelineRequest r = Request();
  r.overrides["scale.factor"] = "5";
  r.overrides["sink.stream"] = "numbers";  // not in the file: added
  Loaded l = Load(r);
  ASSERT_TRUE(l.diag.empty()) << l.diag.format();
  EXPECT_THAT(Params(Node(l.pipeline, "scale")), UnorderedElementsAre(Pair("factor", "5"), Pair("max_pause_us", "0")));
  EXPECT_THAT(Params(Node(l.pipeline, "sink")),
              UnorderedElementsAre(Pair("path", "out/variants_demo/pairs.csv"), Pair("stream", "numbers")));
  Graph g = Build(l.pipeline);
  ASSERT_GE(g.find("scale"), 0);
  EXPECT_DOUBLE_EQ(g.nodes[static_cast<std::size_t>(g.find("scale"))].params.get<double>("factor"), 5.0);
}

TEST(Variants, SetOverrideAppliesAfterTheVariant) {
  PipelineRequest r = Request("quadruple");
  r.overrides["scale.factor"] = "7";
  Loaded l = Load(r);
  ASSERT_TRUE(l.diag.empty()) << l.diag.format();
  EXPECT_THAT(Params(Node(l.pipeline, "scale")), UnorderedElementsAre(Pair("factor", "7"), Pair("max_pause_us", "10")));
}

TEST(Variants, SetOverrideOfAnUnknownNodeIsAnError) {
  PipelineRequest r = Request();
  r.overrides["scaler.factor"] = "5";
  Loaded l = Load(r);
  ASSERT_EQ(l.diag.size(), 1u) << l.diag.format();
  EXPECT_THAT(l.diag.items().front().message, HasSubstr("the pipeline has no node 'scaler'"));
  EXPECT_EQ(l.diag.items().front().where.file, "--set scaler.factor");
}

TEST(Variants, RequestVariablesWinOverDefaults) {
  Loaded d = Load(Request("throttled"));
  ASSERT_TRUE(d.diag.empty()) << d.diag.format();
  EXPECT_EQ(d.pipeline.variables.at("period"), "0.5");
  EXPECT_EQ(Params(Node(d.pipeline, "scale")).at("period"), "0.5");

  PipelineRequest r = Request("throttled");
  r.variables["period"] = "0.125";
  Loaded l = Load(r);
  ASSERT_TRUE(l.diag.empty()) << l.diag.format();
  EXPECT_EQ(l.pipeline.variables.at("period"), "0.125");
  EXPECT_EQ(l.pipeline.variables.at("factor"), "2");  // from defaults, untouched
  EXPECT_EQ(Params(Node(l.pipeline, "scale")).at("period"), "0.125");
}

// A --set of a variable the file never mentions is a typo: the run would silently go without it.
TEST(Variants, SetOfAVariableTheFileNeverMentionsIsAnError) {
  PipelineRequest r = Request("throttled");
  r.variables["perod"] = "0.125";
  Loaded l = Load(r);
  ASSERT_EQ(l.diag.size(), 1u) << l.diag.format();
  EXPECT_EQ(l.diag.items().front().where.file, "--set perod");
  EXPECT_THAT(l.diag.items().front().message, HasSubstr("the pipeline uses no variable 'perod'; did you mean 'period'?"));
}

TEST(Variants, OutDefaultsToOutSlashPipelineName) {
  Loaded d = Load(Request());
  ASSERT_TRUE(d.diag.empty()) << d.diag.format();
  EXPECT_EQ(d.pipeline.variables.at("out"), "out/variants_demo");
  EXPECT_EQ(Params(Node(d.pipeline, "sink")).at("path"), "out/variants_demo/pairs.csv");

  PipelineRequest r = Request();
  r.variables["out"] = "/tmp/elsewhere";
  Loaded l = Load(r);
  ASSERT_TRUE(l.diag.empty()) << l.diag.format();
  EXPECT_EQ(Params(Node(l.pipeline, "sink")).at("path"), "/tmp/elsewhere/pairs.csv");
}

}  // namespace
}  // namespace percept

namespace percept {
namespace {

TEST(Overrides, ListValuesAreGivenInFlowStyle) {
  PipelineRequest r = Request();
  r.overrides["src.times"] = "[0.5, 1.5]";
  Loaded l = Load(r);
  ASSERT_TRUE(l.diag.empty()) << l.diag.format();
  int found = 0;
  for (const auto& p : Node(l.pipeline, "src").params)
    if (p.name == "times") {
      EXPECT_TRUE(p.is_list);
      EXPECT_EQ(p.items, (std::vector<std::string>{"0.5", "1.5"}));
      ++found;
    }
  EXPECT_EQ(found, 1) << "the override did not reach src.times";
  Build(l.pipeline);
}

TEST(Variants, EmptyNameInACombinationIsReported) {
  Loaded l = Load(Request("fast++slow"));
  EXPECT_THAT(l.diag.format(), ::testing::HasSubstr("'fast++slow' names an empty variant"));
}

TEST(Variants, ATrailingPlusOrAVariantNamedTwiceIsReported) {
  EXPECT_THAT(Load(Request("triple+")).diag.format(), ::testing::HasSubstr("'triple+' ends with '+'"));
  EXPECT_THAT(Load(Request("triple+triple")).diag.format(), ::testing::HasSubstr("variant 'triple' is named twice"));
  EXPECT_TRUE(Load(Request("triple+throttled")).diag.empty()) << Load(Request("triple+throttled")).diag.format();
}

}  // namespace
}  // namespace percept
