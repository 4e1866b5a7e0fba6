// One test per class of pipeline problem that `percept validate` reports before anything runs: the
// message names what is wrong (node, type, port, both types, a suggestion) and points at the
// offending text. Every fixture is written inline; each expected line:column was counted by hand
// from the fixture text (line 1 is the text right after `R"yaml(`; columns from 1), never taken
// from the loader's output.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "percept/runtime/diagnostics.hpp"
#include "percept/runtime/graph.hpp"
#include "percept/runtime/pipeline.hpp"
#include "percept/runtime/registry.hpp"

namespace percept {
namespace {

using ::testing::HasSubstr;

Registry& PluginRegistry() {
  static Registry* registry = [] {
    auto* r = new Registry();
    r->load_from({PERCEPT_PLUGIN_DIR, PERCEPT_TEST_PLUGIN_DIR});
    return r;
  }();
  return *registry;
}

struct Expected {
  int line;
  int column;
  std::vector<std::string> message;  // substrings of the message
  std::vector<std::string> fix;      // substrings of the fix
};

class Validation : public ::testing::Test {
 protected:
  void SetUp() override {
    const Registry& registry = PluginRegistry();
    ASSERT_TRUE(registry.problems().empty()) << registry.problems().front().path << ": " << registry.problems().front().reason;
    for (const char* type : {"synthetic_source", "throttle", "tee", "csv_sink", "number_source", "pair", "accumulate", "jitter"})
      ASSERT_NE(registry.find(type), nullptr) << "node type " << type << " was not loaded";
    dir_ = std::filesystem::temp_directory_path() / ("percept_validation_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }

  void TearDown() override {
    if (HasFailure() || path_.empty()) return;  // a failing fixture is kept for a look
    std::error_code ec;
    std::filesystem::remove(path_, ec);
    std::filesystem::remove(dir_, ec);  // only once empty
  }

  // Writes `yaml` to <test name>.yaml, loads it and builds its graph; returns every problem found.
  Diagnostics Check(std::string_view yaml, PipelineRequest request = {}) {
    path_ = (dir_ / (std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".yaml")).string();
    std::ofstream(path_, std::ios::binary) << yaml;
    request.path = path_;
    Diagnostics diag;
    LoadedPipeline loaded = load_pipeline(request, diag);
    build_graph(loaded.file.name, loaded.nodes, PluginRegistry(), diag);
    return diag;
  }

  // A source and a throttle whose period is `period` (quoted), under `defaults` (each line indented
  // two spaces); the period is on line 10 + the number of default lines, column 22.
  Diagnostics CheckWithDefaults(const std::string& defaults, const std::string& period) {
    return Check("pipeline: p\ndefaults:\n" + defaults + R"yaml(nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2]}
  thin:
    type: throttle
    inputs: {in: src.out}
    params: {period: ")yaml" +
                 period + "\"}\n");
  }

  // Checks one diagnostic against the expectation, and that the formatted report shows it as
  // `file:line:column: error: message` followed by its fix.
  void ExpectDiagnostic(const Diagnostics& diag, const Diagnostic& d, const Expected& e) {
    SCOPED_TRACE("all problems:\n" + diag.format());
    EXPECT_EQ(d.where.file, path_);
    EXPECT_EQ(d.where.line, e.line) << d.message;
    EXPECT_EQ(d.where.column, e.column) << d.message;
    for (const auto& part : e.message) EXPECT_THAT(d.message, HasSubstr(part));
    for (const auto& part : e.fix) EXPECT_THAT(d.fix, HasSubstr(part));
    std::string line = path_ + ":" + std::to_string(e.line) + ":" + std::to_string(e.column) + ": error: " + d.message;
    if (!d.where.yaml_path.empty()) line += " [at " + d.where.yaml_path + "]";
    line += "\n";
    if (!d.fix.empty()) line += "  fix: " + d.fix + "\n";
    EXPECT_THAT(diag.format(), HasSubstr(line));
  }

  // The pipeline has exactly this one problem, at line:column, with these parts in its message and fix.
  void ExpectOnly(const Diagnostics& diag, int line, int column, std::vector<std::string> message, std::vector<std::string> fix = {}) {
    ASSERT_EQ(diag.size(), 1u) << diag.format();
    ExpectDiagnostic(diag, diag.items().front(), Expected{line, column, std::move(message), std::move(fix)});
    EXPECT_THAT(diag.format(), HasSubstr("\n1 error; nothing was run.\n"));
  }

  // Among the problems, one is at line:column and matches.
  void ExpectHas(const Diagnostics& diag, int line, int column, std::vector<std::string> message, std::vector<std::string> fix = {}) {
    for (const auto& d : diag.items())
      if (d.where.line == line && d.where.column == column)
        return ExpectDiagnostic(diag, d, Expected{line, column, std::move(message), std::move(fix)});
    ADD_FAILURE() << "no problem at " << line << ":" << column << "; got:\n" << diag.format();
  }

  std::filesystem::path dir_;
  std::string path_;
};

TEST_F(Validation, ValidPipelineHasNoProblems) {
  // The base that every fixture below breaks in one place.
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2]}
  thin:
    type: throttle
    inputs: {in: src.out}
    params: {period: 0.5}
)yaml");
  EXPECT_TRUE(diag.empty()) << diag.format();
}

TEST_F(Validation, YamlSyntaxErrorPointsAtTheOffendingCharacter) {
  // Line 5: `    params: {times: [0.1, 0.2}`; the `}` closing the sequence is column 30.
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2}
)yaml");
  ExpectOnly(diag, 5, 30, {"YAML syntax error", "illegal flow end"}, {"fix the YAML syntax"});
}

TEST_F(Validation, ATabInTheIndentationIsNamedWhereItIs) {
  // Line 4 is indented with a tab (column 1); yaml-cpp itself reports a missing end of map later.
  Diagnostics diag = Check("pipeline: p\nnodes:\n  src:\n\ttype: number_source\n");
  ExpectOnly(diag, 4, 1, {"YAML syntax error: a tab in the indentation"}, {"indent with spaces"});
}

TEST_F(Validation, AnUnquotedVariableInAFlowMapIsNamedWithTheQuotingThatFixesIt) {
  // Line 6: `    params: {period: ${period}}`; yaml-cpp reads `$` as the value and the `{` after it as a
  // new collection, then reports the map never closed. The `$` is column 22.
  Diagnostics diag = Check(R"yaml(pipeline: p
defaults: {period: 0.5}
nodes:
  thin:
    type: throttle
    params: {period: ${period}}
)yaml");
  ExpectOnly(diag, 6, 22, {"YAML syntax error: an unquoted ${…} inside { } or [ ]"}, {R"(quote the value, as in {path: "${input})"});
  // A flow map over several lines; an apostrophe and a `#` inside plain scalars change nothing.
  diag = Check(
      "pipeline: p\ndoc: {note: don't, url: a#b}\ndefaults: {period: 0.5}\nnodes:\n  thin:\n    type: throttle\n"
      "    params: {\n      period: ${period}\n    }\n");
  ExpectOnly(diag, 8, 15, {"an unquoted ${…} inside { } or [ ]"}, {"quote the value"});
  // A `[` inside a plain scalar opens nothing: an unclosed map elsewhere is not blamed on its `${x}`.
  diag = Check(
      "pipeline: p\ndefaults:\n  input: data[1]/${x}\n  period: 0.5\nnodes:\n  thin:\n    type: throttle\n"
      "    params: {period: 0.5\n  other:\n    type: throttle\n");
  ASSERT_EQ(diag.items().size(), 1u) << diag.format();
  EXPECT_THAT(diag.items()[0].message, ::testing::Not(::testing::HasSubstr("unquoted")));
  // Nor a `${x}` inside quotes with escapes, in a block scalar, or in a quoted scalar over two lines.
  for (const std::string valid_line : {"doc: {msg: 'it''s ${x}'}", R"(doc: {cmd: "say \"hi\" ${x}"})",
                                       "doc: |\n  [draft ${x}\ndefaults: {x: 1}", "doc: \"a long text\n  [see ${x} notes\""}) {
    diag = Check("pipeline: p\n" + valid_line + "\nnodes:\n  thin:\n    type: throttle\n    params: {period: 0.5, x: [1, 2}\n");
    ASSERT_EQ(diag.items().size(), 1u) << valid_line << "\n" << diag.format();
    EXPECT_THAT(diag.items()[0].message, ::testing::Not(::testing::HasSubstr("unquoted"))) << valid_line;
  }
  // Quoted, it is a variable like any other.
  EXPECT_TRUE(Check("pipeline: p\ndefaults: {period: 0.5}\nnodes:\n  src:\n    type: number_source\n"
                    "    params: {times: [\"${period}\"]}\n")
                  .empty());
}

TEST_F(Validation, ANodeNameWithADotIsRefused) {
  // Line 3: `  thin.x:`; inputs name ports as <node>.<port>, so this node could never be connected.
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  thin.x:
    type: number_source
    params: {times: [0.1]}
)yaml");
  ExpectOnly(diag, 3, 3, {"'thin.x' cannot name a node"}, {"letters, digits, '_' and '-'"});
}

TEST_F(Validation, AnEmptyParameterNamesTheNodeAndSaysWhatToGive) {
  // Line 5: `    params: {times: ~}`; the value starts at column 21.
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  src:
    type: number_source
    params: {times: ~}
)yaml");
  ExpectOnly(diag, 5, 21, {"parameter 'times' of node 'src' is empty"}, {"give it a value"});
}

TEST_F(Validation, ANodeWithNoneOfItsOptionalInputsConnectedWouldNeverRun) {
  // A variant adding `fusoin` (for `fusion`) makes such a node. Line 6: `  fusoin:`.
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  src:
    type: number_source
    params: {times: [0.1]}
  fusoin:
    type: product
)yaml");
  ExpectOnly(diag, 6, 3, {"node 'fusoin' (product) has none of its inputs connected (audio, vision", "so it would never run"},
             {"or remove the node"});
}

TEST_F(Validation, TwoNodesWritingOneFileAreRefusedBeforeTheRun) {
  // Line 10: `    params: {path: out/./n.csv}`, the second spelling of out/n.csv (value at column 20).
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  src:
    type: number_source
    params: {times: [0.1]}
  a: {type: csv_sink, inputs: {in: src.out}, params: {path: out/n.csv}}
  b:
    type: jsonl_sink
    inputs: {in: src.out}
    params: {path: out/./n.csv}
)yaml");
  ExpectOnly(diag, 10, 20, {"node 'b' (jsonl_sink) writes 'out/./n.csv', which node 'a' writes too"}, {"give each a file of its own"});
}

TEST_F(Validation, UnknownNodeTypeSuggestsNearestType) {
  // Line 7: `    type: throtle`; the value starts at column 11.
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2]}
  thin:
    type: throtle
    inputs: {in: src.out}
)yaml");
  ExpectOnly(diag, 7, 11, {"unknown node type 'throtle'", "node 'thin'", "did you mean 'throttle'?"}, {"`percept plugins`"});
}

TEST_F(Validation, UnknownKeyInNodeSuggestsAllowedKey) {
  // Line 9: `    parms: {period: 0.5}`; the key starts at column 5.
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2]}
  thin:
    type: throttle
    inputs: {in: src.out}
    parms: {period: 0.5}
)yaml");
  ExpectOnly(diag, 9, 5, {"unknown key 'parms'", "in node 'thin'", "did you mean 'params'?"},
             {"allowed keys are doc, inputs, params, sync, type"});
}

TEST_F(Validation, UnknownTopLevelKeySuggestsAllowedKey) {
  // Line 2: `docs: ...` at column 1.
  Diagnostics diag = Check(R"yaml(pipeline: p
docs: a pipeline with a typo
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2]}
)yaml");
  ExpectOnly(diag, 2, 1, {"unknown key 'docs'", "in the pipeline", "did you mean 'doc'?"},
             {"allowed keys are defaults, doc, nodes, pipeline, plugin_path, variants"});
}

TEST_F(Validation, DuplicateKeyIsReportedAtTheSecondOccurrence) {
  // yaml-cpp keeps both entries silently; the loader reports the second `src:` (line 9, column 3).
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2]}
  sum:
    type: total
    inputs: {in: src.out}
  src:
    type: number_source
    params: {times: [0.5]}
)yaml");
  ExpectOnly(diag, 9, 3, {"duplicate key 'src'", "`nodes`"}, {"remove one of them"});
}

TEST_F(Validation, MissingRequiredParameterIsReportedAtTheNode) {
  // The node key `src:` is line 3, column 3.
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  src:
    type: number_source
  sum:
    type: total
    inputs: {in: src.out}
)yaml");
  ExpectOnly(diag, 3, 3, {"node 'src' (number_source)", "missing required parameter 'times'", "when to emit"},
             {"add `times: <a list of numbers (s)>` under nodes.src.params"});
}

TEST_F(Validation, WrongParameterTypeSaysWhatWasExpected) {
  // Line 9: `    params: {period: abc}`; `abc` starts at column 22.
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2]}
  thin:
    type: throttle
    inputs: {in: src.out}
    params: {period: abc}
)yaml");
  ExpectOnly(diag, 9, 22, {"parameter 'period' of node 'thin' (throttle)", "expected a number > 0 (s), got 'abc'"},
             {"give period a number > 0 (s)"});
}

TEST_F(Validation, ValueOutOfRangeNamesTheRange) {
  // Line 9: `    params: {period: <value>}`; the value is column 22 (the lower bound 0 is exclusive).
  auto with_period = [&](const std::string& value) {
    return Check(R"yaml(pipeline: p
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2]}
  thin:
    type: throttle
    inputs: {in: src.out}
    params: {period: )yaml" +
                 value + "}\n");
  };
  ExpectOnly(with_period("0"), 9, 22,
             {"parameter 'period' of node 'thin' (throttle)", "value 0 is out of range: expected a number > 0 (s)"},
             {"give period a number > 0 (s) (period: minimum time between packets let through)"});
  // Times are int64 nanoseconds: 1e12 s would overflow where a node converts it.
  ExpectOnly(with_period("1e12"), 9, 22, {"parameter 'period' of node 'thin' (throttle)", "beyond the largest time Percept can represent"});
  // ... and a positive time under 1 ns would become 0 ns, a period that divides by zero.
  ExpectOnly(with_period("1e-10"), 9, 22, {"parameter 'period' of node 'thin' (throttle)", "value 1e-10 s is shorter than 1 ns"});
}

TEST_F(Validation, InfiniteValueIsNotANumberANodeCanUse) {
  // Line 5: `    params: {frequency: .inf}`; `.inf` is column 25.
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  src:
    type: synthetic_source
    params: {frequency: .inf}
)yaml");
  ExpectOnly(diag, 5, 25, {"parameter 'frequency' of node 'src' (synthetic_source)", "value inf is not a finite number"});
}

TEST_F(Validation, PluginPathThatDoesNotExistIsReported) {
  // Line 2: `plugin_path: [no/such/folder]`; the item is column 15.
  Diagnostics diag = Check(R"yaml(pipeline: p
plugin_path: [no/such/folder]
nodes:
  src:
    type: number_source
    params: {times: [0.1]}
)yaml");
  ExpectOnly(diag, 2, 15, {"plugin_path 'no/such/folder' does not exist"}, {"relative ones are taken from the pipeline file's folder"});
}

TEST_F(Validation, APluginPathThatIsAMapIsRefused) {
  // Line 2: `plugin_path: {a: 1}`, a map where a folder or a list of folders belongs; column 14.
  Diagnostics diag = Check(R"yaml(pipeline: p
plugin_path: {a: 1}
nodes:
  src:
    type: number_source
    params: {times: [0.1]}
)yaml");
  ExpectOnly(diag, 2, 14, {"a plugin folder must be a single value"});
}

TEST_F(Validation, ValueNotAmongChoicesListsTheChoices) {
  // Line 5: `    params: {signal: square}`; `square` starts at column 22.
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  tone:
    type: synthetic_source
    params: {signal: square}
)yaml");
  ExpectOnly(diag, 5, 22,
             {"parameter 'signal' of node 'tone' (synthetic_source)",
              "'square' is not a valid choice: expected one of: sine, noise, impulses, silence"},
             {"signal: what to emit"});
}

TEST_F(Validation, UnknownParameterSuggestsNearestName) {
  // Line 9: `    params: {perod: 0.5}`; the key `perod` starts at column 14.
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2]}
  thin:
    type: throttle
    inputs: {in: src.out}
    params: {perod: 0.5}
)yaml");
  ExpectOnly(diag, 9, 14, {"unknown parameter 'perod' of node 'thin' (throttle)", "did you mean 'period'?"},
             {"parameters of throttle are 'period'", "`percept inspect throttle`"});
}

TEST_F(Validation, UnknownInputPortSuggestsNearestPort) {
  // Line 8: `    inputs: {input: src.out}`; the misspelled port key `input` starts at column 14. The port
  // that was meant, `in`, is then also reported unconnected, at the node key (line 6, column 3).
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2]}
  thin:
    type: throttle
    inputs: {input: src.out}
)yaml");
  ASSERT_EQ(diag.size(), 2u) << diag.format();
  ExpectHas(diag, 8, 14, {"node 'thin' (throttle) has no input 'input'", "did you mean 'in'?"}, {"inputs of throttle are 'in'"});
  ExpectHas(diag, 6, 3, {"required input 'in' (Any) of node 'thin' (throttle) is not connected"});
}

TEST_F(Validation, UnknownSourceNodeSuggestsNearestNode) {
  // Line 8: `    inputs: {in: srcc.out}`; `srcc.out` starts at column 18.
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2]}
  thin:
    type: throttle
    inputs: {in: srcc.out}
)yaml");
  ExpectOnly(diag, 8, 18, {"input 'in' of node 'thin' (throttle) connects to unknown node 'srcc'", "did you mean 'src'?"},
             {"<node>.<output port>"});
}

TEST_F(Validation, UnknownOutputPortSuggestsNearestPort) {
  // Line 8: `    inputs: {in: src.output}`; `src.output` starts at column 18.
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2]}
  thin:
    type: throttle
    inputs: {in: src.output}
)yaml");
  ExpectOnly(diag, 8, 18,
             {"input 'in' of node 'thin' (throttle) connects to 'src.output'", "'src' (number_source) has no output 'output'",
              "did you mean 'out'?"},
             {"outputs of number_source are 'out'"});
}

TEST_F(Validation, UnconnectedRequiredInputIsReportedAtTheNode) {
  // The node key `thin:` is line 6, column 3.
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2]}
  thin:
    type: throttle
)yaml");
  ExpectOnly(diag, 6, 3, {"required input 'in' (Any) of node 'thin' (throttle) is not connected"},
             {"add `in: <node>.<port>` under nodes.thin.inputs"});
}

TEST_F(Validation, PortTypeMismatchNamesBothEndsAndBothTypes) {
  // Line 10: `    inputs: {a: tone.frames}`; `tone.frames` starts at column 17. `nums.out` is the only
  // Number output, so it is the suggested fix.
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  tone:
    type: synthetic_source
  nums:
    type: number_source
    params: {times: [0.1, 0.2]}
  both:
    type: pair
    inputs: {a: tone.frames}
)yaml");
  ExpectOnly(diag, 10, 17, {"input 'a' of node 'both' (pair) takes Number", "'tone.frames' (synthetic_source) produces AudioFrame"},
             {"connect 'both.a' to a Number output, e.g. 'nums.out'"});
}

TEST_F(Validation, UndeclaredCyclePrintsTheCycle) {
  // acc reads jit, jit reads acc, and neither connection is a back-edge. The search enters the cycle
  // at acc (the first node of it in file order) and closes it at jit, whose key is line 9, column 3.
  // The fix marks acc's `previous`, which declares an initial value; marking jit's only input would
  // leave jit fed by a back-edge alone.
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2]}
  acc:
    type: accumulate
    inputs: {x: src.out, previous: jit.out}
  jit:
    type: jitter
    inputs: {in: acc.sum}
)yaml");
  ExpectOnly(diag, 9, 3, {"cycle without a back-edge: acc <- jit <- acc"},
             {"`previous: {from: jit.out, back_edge: true}` under nodes.acc.inputs", "or remove the cycle"});
}

TEST_F(Validation, ASyncPrimaryOnABackEdgeCannotDriveTheNode) {
  // Line 9: `    sync: {policy: latest, primary: previous}`; the map starts at column 11. A back-edge
  // holds only the latest value before each set, so no set would ever form.
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2]}
  acc:
    type: accumulate
    inputs: {x: src.out, previous: {from: acc.sum, back_edge: true}}
    sync: {policy: latest, primary: previous}
)yaml");
  ExpectOnly(diag, 9, 11, {"sync primary 'previous' of node 'acc' (accumulate) is a back-edge", "cannot drive the node"},
             {"name a connected input without `back_edge: true` as `primary`"});
}

TEST_F(Validation, ASyncToleranceOrPrimaryThePolicyDoesNotUseIsRefused) {
  auto with_sync = [&](const std::string& sync) {
    return Check(R"yaml(pipeline: p
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2]}
  both:
    type: pair
    inputs: {a: src.out, b: src.out}
    sync: )yaml" +
                 sync + "\n");
  };
  // Line 9: `    sync: {tolerance: 5}`; the value 5 is at column 23.
  ExpectOnly(with_sync("{tolerance: 5}"), 9, 23, {"a sync tolerance applies to policy nearest only, and this one is exact"},
             {"write `policy: nearest` to pair packets within the tolerance, or leave the tolerance out"});
  ExpectOnly(with_sync("{policy: exact, primary: a}"), 9, 36, {"exact sync has no primary input"},
             {"write `policy: nearest` or `policy: latest` for sets driven by one input, or leave `primary` out"});
  EXPECT_TRUE(with_sync("{policy: nearest, tolerance: 5, primary: a}").empty());
}

TEST_F(Validation, AnInfiniteSyncToleranceIsRefused) {
  // Line 8: `    sync: {policy: nearest, tolerance: .inf}`; the map starts at column 11.
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2]}
  both:
    type: pair
    sync: {policy: nearest, tolerance: .inf}
    inputs: {a: src.out}
)yaml");
  ExpectOnly(diag, 8, 11, {"sync tolerance of node 'both' is inf s"}, {"give a finite tolerance in seconds from 0 to 9.2e+09"});
}

TEST_F(Validation, ANodeFedOnlyThroughBackEdgesWouldNeverRun) {
  // Line 6 is thin's key (column 3). Its one input is a back-edge that closes no cycle: no input set
  // would ever form, and every output downstream would stay empty.
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2]}
  thin:
    type: throttle
    inputs: {in: {from: src.out, back_edge: true}}
    params: {period: 0.5}
)yaml");
  ExpectOnly(diag, 6, 3, {"node 'thin' (throttle) is fed only through back-edges (in), so it would never run"},
             {"connect an input of the node without `back_edge: true`"});
}

TEST_F(Validation, AnEmptyNodesMapIsRefused) {
  // Line 2: `nodes: {}`; the map starts at column 8.
  Diagnostics diag = Check("pipeline: p\nnodes: {}\n");
  ExpectOnly(diag, 2, 8, {"the pipeline's `nodes` map is empty"}, {"name each node under `nodes:`"});
}

TEST_F(Validation, UndefinedVariableSuggestsNearestVariable) {
  // Line 11: `    params: {period: "${perod}"}`; the quoted value starts at column 22.
  Diagnostics diag = Check(R"yaml(pipeline: p
defaults:
  period: 0.5
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2]}
  thin:
    type: throttle
    inputs: {in: src.out}
    params: {period: "${perod}"}
)yaml");
  ExpectOnly(diag, 11, 22, {"undefined variable '${perod}'", "did you mean 'period'?"},
             {"pass `--set perod=<value>` or add `perod: <value>` under `defaults:`"});
}

TEST_F(Validation, VariablesMayChainAnyDepthButACycleIsNamedOnce) {
  // Nine variables, each the next's value: a chain, not a cycle.
  std::string chain;
  for (char c = 'a'; c < 'i'; ++c) chain += std::string("  ") + c + ": ${" + static_cast<char>(c + 1) + "}\n";
  EXPECT_TRUE(CheckWithDefaults(chain + "  i: 0.5\n", "${a}").empty());
  // Line 12: `    params: {period: "${a}"}` (column 22), with a and b defined by each other.
  ExpectOnly(CheckWithDefaults("  a: ${b}\n  b: \"${a}${a}\"\n", "${a}"), 12, 22, {"variable 'a' refers to itself: a -> b -> a"},
             {"give one of them a value that does not use the others"});
}

TEST_F(Validation, ACycleEnteredByTwoMembersIsNamedOnceAndDoublingVariablesAreCut) {
  const Diagnostics cycle = CheckWithDefaults("  a: ${b}\n  b: ${a}\n  c: ${b}\n", "${c}${a}");
  ASSERT_EQ(cycle.size(), 1u) << cycle.format();
  EXPECT_THAT(cycle.format(), HasSubstr("refers to itself: b -> a -> b"));
  // Forty variables, each twice the next: 2^40 characters, refused long before, and at once even
  // behind an undefined one (each expansion is kept, failed or not).
  std::string doubling = "  v40: x\n";
  for (int i = 39; i >= 0; --i)
    doubling += "  v" + std::to_string(i) + ": \"${v" + std::to_string(i + 1) + "}${v" + std::to_string(i + 1) + "}\"\n";
  const Diagnostics huge = CheckWithDefaults(doubling, "${nope}${v0}");
  EXPECT_THAT(huge.format(), HasSubstr("undefined variable '${nope}'"));
  EXPECT_THAT(huge.format(), HasSubstr("the value expands to more than 1048576 characters"));
  // `plugin_path:` with nothing after it names no folder.
  EXPECT_TRUE(Check("pipeline: p\nplugin_path:\nnodes:\n  src: {type: number_source, params: {times: [0.1]}}\n").empty());
}

TEST_F(Validation, ABadSubstitutedValueSaysWhereTheValueCameFrom) {
  // Line 11: `    params: {period: "${period}"}`, where the value is used (column 22); the value
  // itself came from --set in one run and from defaults: in the other.
  constexpr std::string_view yaml = R"yaml(pipeline: p
defaults:
  period: -1
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2]}
  thin:
    type: throttle
    inputs: {in: src.out}
    params: {period: "${period}"}
)yaml";
  PipelineRequest from_set;
  from_set.variables["period"] = "abc";
  ExpectOnly(Check(yaml, from_set), 11, 22, {"parameter 'period' of node 'thin'", "got 'abc'", "${period} = 'abc', from --set period=abc"});
  ExpectOnly(Check(yaml), 11, 22, {"out of range", "${period} = '-1', from defaults:"});
}

TEST_F(Validation, UnknownVariantSuggestsNearestAndListsTheKnownOnes) {
  // Reported at the `variants:` key: line 9, column 1.
  PipelineRequest request;
  request.variant = "fsat";
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2]}
  thin:
    type: throttle
    inputs: {in: src.out}
variants:
  slow:
    doc: one packet every 2 s
    nodes:
      thin: {params: {period: 2}}
  fast:
    nodes:
      thin: {params: {period: 0.1}}
)yaml",
                           request);
  ExpectOnly(diag, 9, 1, {"unknown variant 'fsat'", "did you mean 'fast'?"}, {"variants of this pipeline: base, slow, fast"});
}

TEST_F(Validation, AVariantPatchingAMisspelledNodeSuggestsTheNearestOne) {
  // The patch of `thn` is read as a new node without a type, at its key: line 12, column 7.
  PipelineRequest request;
  request.variant = "slow";
  ExpectOnly(Check(R"yaml(pipeline: p
nodes:
  src:
    type: number_source
    params: {times: [0.1]}
  thin:
    type: throttle
    inputs: {in: src.out}
variants:
  slow:
    nodes:
      thn: {params: {period: 2}}
)yaml",
                   request),
             12, 7, {"variant 'slow' adds node 'thn' without a `type`", "did you mean 'thin'?"});
}

TEST_F(Validation, SeveralProblemsAreReportedTogetherInFileOrder) {
  // Found in the order 17:5 (unknown key, parser), 12:22 (undefined variable, substitution), then
  // 5:22 (bad choice) and 8:17 (type mismatch) by the graph builder; reported sorted by position.
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  tone:
    type: synthetic_source
    params: {signal: square}
  both:
    type: pair
    inputs: {a: tone.frames}
  thin:
    type: throttle
    inputs: {in: tone.frames}
    params: {period: "${nope}"}
  csv:
    type: csv_sink
    inputs: {in: thin.out}
    params: {path: out.csv}
    colour: red
)yaml");
  ASSERT_EQ(diag.size(), 4u) << diag.format();
  ExpectHas(diag, 5, 22, {"'square' is not a valid choice"});
  ExpectHas(diag, 8, 17, {"input 'a' of node 'both' (pair) takes Number"});
  ExpectHas(diag, 12, 22, {"undefined variable '${nope}'"});
  ExpectHas(diag, 17, 5, {"unknown key 'colour' in node 'csv'"});

  const std::string report = diag.format();
  std::vector<std::size_t> at;
  for (const char* position : {":5:22: error: ", ":8:17: error: ", ":12:22: error: ", ":17:5: error: "}) {
    at.push_back(report.find(path_ + position));
    ASSERT_NE(at.back(), std::string::npos) << position << " missing from:\n" << report;
  }
  for (std::size_t i = 1; i < at.size(); ++i) EXPECT_LT(at[i - 1], at[i]) << "not in file order:\n" << report;
  const std::string count = "4 errors; nothing was run.\n";
  ASSERT_GE(report.size(), count.size());
  EXPECT_EQ(report.substr(report.size() - count.size()), count) << report;
}

TEST_F(Validation, ConsumersOfANodeWithAnUnknownTypeAreNotReportedAgain) {
  // Line 4: `    type: synthetic_sourse`; the value starts at column 11. `thin` reads from `src`, which
  // cannot be built: that is one problem, not two.
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  src:
    type: synthetic_sourse
  thin:
    type: throttle
    inputs: {in: src.frames}
)yaml");
  ExpectOnly(diag, 4, 11, {"unknown node type 'synthetic_sourse'", "did you mean 'synthetic_source'"});
}

TEST_F(Validation, UndefinedVariableInAListIsReportedAtTheItem) {
  // Line 5: `    params: {times: [0.1, "${nope}"]}`; the quoted item starts at column 27.
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  src:
    type: number_source
    params: {times: [0.1, "${nope}"]}
)yaml");
  ExpectOnly(diag, 5, 27, {"undefined variable '${nope}'"});
}

TEST_F(Validation, DuplicateInputIsReportedOnceAndTheFirstConnectionKept) {
  // Line 8: `    inputs: {in: src.out, in: srcc.out}`; the second `in` key starts at column 27. The broken
  // second connection is not checked: YAML keeps the first.
  Diagnostics diag = Check(R"yaml(pipeline: p
nodes:
  src:
    type: number_source
    params: {times: [0.1]}
  thin:
    type: throttle
    inputs: {in: src.out, in: srcc.out}
)yaml");
  ExpectOnly(diag, 8, 27, {"duplicate key 'in'"});
}

}  // namespace
}  // namespace percept
