// Parameter declarations: parsing and validation against the declaration, defaults, expectations.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "percept/node.hpp"

namespace percept {
namespace {

using ::testing::HasSubstr;

const ParamValue& ok(const std::variant<ParamValue, std::string>& parsed) {
  if (const auto* reason = std::get_if<std::string>(&parsed)) ADD_FAILURE() << *reason;
  return std::get<ParamValue>(parsed);
}
std::string refused(const std::variant<ParamValue, std::string>& parsed) {
  EXPECT_TRUE(std::holds_alternative<std::string>(parsed));
  return std::holds_alternative<std::string>(parsed) ? std::get<std::string>(parsed) : "";
}

TEST(Parameters, NumbersParseFromYamlScalars) {
  auto spec = ParamSpec::real("mic_distance", "distance").range(0.01, 1.0).in_unit("m");
  EXPECT_DOUBLE_EQ(std::get<double>(ok(parse_param(spec, "0.135"))), 0.135);
  EXPECT_DOUBLE_EQ(std::get<double>(ok(parse_param(spec, "1.35e-1"))), 0.135);
  EXPECT_THAT(refused(parse_param(spec, "0.135m")), HasSubstr("expected a number in [0.01, 1] (m), got '0.135m'"));
  EXPECT_EQ(std::get<std::int64_t>(ok(parse_param(ParamSpec::integer("n", ""), "-42"))), -42);
  EXPECT_THAT(refused(parse_param(ParamSpec::integer("n", ""), "4.5")), HasSubstr("an integer"));
}

TEST(Parameters, RangesAreCheckedIncludingExclusiveLowerBounds) {
  auto period = ParamSpec::real("period", "").greater_than(0).in_unit("s");
  EXPECT_FALSE(check_param(period, 0.001).has_value());
  EXPECT_THAT(check_param(period, 0.0).value_or(""), HasSubstr("value 0 is out of range: expected a number > 0 (s)"));
  auto list = ParamSpec::real_list("delays", "").range(0, 1);
  EXPECT_THAT(check_param(list, std::vector<double>{0.5, 2.0}).value_or(""), HasSubstr("value 2 is out of range"));
}

// Nodes read integers as int: 2^32 + 16000 would otherwise arrive as 16000.
TEST(Parameters, IntegersBeyond32BitsAreRefused) {
  auto rate = ParamSpec::integer("expect_rate", "").at_least(0);
  EXPECT_FALSE(check_param(rate, std::int64_t{2147483647}).has_value());
  EXPECT_THAT(check_param(rate, std::int64_t{4294983296}).value_or(""),
              HasSubstr("value 4294983296 does not fit a 32-bit integer (-2147483648 to 2147483647): expected an integer >= 0"));
  auto unbounded = ParamSpec::integer("n", "");
  EXPECT_THAT(check_param(unbounded, std::int64_t{-2147483649}).value_or(""), HasSubstr("value -2147483649 does not fit a 32-bit integer"));
  auto list = ParamSpec::integer_list("channels", "");
  EXPECT_THAT(check_param(list, std::vector<std::int64_t>{0, 1, std::int64_t{1} << 40}).value_or(""),
              HasSubstr("does not fit a 32-bit integer"));
}

TEST(Parameters, ChoicesAndBooleans) {
  auto window = ParamSpec::choice("window", {"hann", "hamming", "rect"}, "window function");
  EXPECT_FALSE(check_param(window, std::string("hann")).has_value());
  EXPECT_THAT(check_param(window, std::string("blackman")).value_or(""), HasSubstr("expected one of: hann, hamming, rect"));
  EXPECT_EQ(std::get<bool>(ok(parse_param(ParamSpec::boolean("b", ""), "true"))), true);
  EXPECT_THAT(refused(parse_param(ParamSpec::boolean("b", ""), "maybe")), HasSubstr("true or false"));
}

TEST(Parameters, ListsNeedSequencesAndTypedElements) {
  auto list = ParamSpec::integer_list("ids", "");
  EXPECT_EQ(std::get<std::vector<std::int64_t>>(ok(parse_param_list(list, {"1", "2"}))), (std::vector<std::int64_t>{1, 2}));
  EXPECT_THAT(refused(parse_param_list(list, {"1", "x"})), HasSubstr("got element 'x'"));
  EXPECT_THAT(refused(parse_param(list, "1")), HasSubstr("a YAML sequence"));
  EXPECT_THAT(refused(parse_param_list(ParamSpec::real("x", ""), {"1"})), HasSubstr("got a sequence"));
}

TEST(Parameters, DefaultsTakeTheDeclaredType) {
  auto real = ParamSpec::real("gain", "").defaults_to(2);
  EXPECT_TRUE(std::holds_alternative<double>(*real.default_value)) << "an int literal for a double parameter is stored as double";
  auto integer = ParamSpec::integer("n", "").defaults_to(3);
  EXPECT_TRUE(std::holds_alternative<std::int64_t>(*integer.default_value));
  auto fraction = ParamSpec::real("amplitude", "").defaults_to(0.5);
  EXPECT_DOUBLE_EQ(std::get<double>(*fraction.default_value), 0.5);
  EXPECT_TRUE(ParamSpec::path("p", "").required());
  EXPECT_FALSE(fraction.required());
}

TEST(Parameters, TypedReadsOfValidatedValues) {
  Parameters p;
  p.set("n", std::int64_t{7});
  p.set("x", 0.25);
  p.set("s", std::string("hann"));
  EXPECT_EQ(p.get<int>("n"), 7);
  EXPECT_DOUBLE_EQ(p.get<double>("n"), 7.0) << "an int parameter reads as double";
  EXPECT_DOUBLE_EQ(p.get<double>("x"), 0.25);
  EXPECT_EQ(p.get<std::string>("s"), "hann");
  EXPECT_THROW(p.get<std::string>("x"), std::logic_error);
  EXPECT_THROW(p.get<double>("undeclared"), std::logic_error);
}

struct Sample {
  static constexpr Input<AudioFrame> kAudio{"audio", "frames"};
  static constexpr Output<DirectionEstimate> kDirection{"direction", "estimates"};
  static constexpr Output<AnyMessage> kEcho{"echo", "the input again"};
};

TEST(NodeContract, PortsCarryTheirMessageTypeNames) {
  NodeContract c =
      NodeContract("sample", "a sample node").input(Sample::kAudio).output(Sample::kDirection).output(Sample::kEcho, Sample::kAudio);
  ASSERT_NE(c.find_input("audio"), nullptr);
  EXPECT_EQ(c.find_input("audio")->type, "AudioFrame");
  EXPECT_EQ(c.find_output("direction")->type, "DirectionEstimate");
  EXPECT_EQ(c.find_output("echo")->type, "Any");
  EXPECT_EQ(c.find_output("echo")->type_follows, "audio");
  EXPECT_EQ(c.find_input("nothing"), nullptr);
  EXPECT_FALSE(c.is_source());
}

}  // namespace
}  // namespace percept
