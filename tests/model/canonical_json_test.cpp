// The canonical bytes that are hashed and signed, against bytes written by hand from the rules
// in canonical_json.hpp (and the README).
#include "pneumo/model/canonical_json.hpp"

#include <gtest/gtest.h>

namespace pneumo::model {
namespace {

TEST(CanonicalJson, SortsKeysPrintsDoublesWith17DigitsAndKeepsIntegers) {
  const nlohmann::json j = nlohmann::json::parse(
      R"({"b": 1, "a": [0.1, true, null, "x\"y\n"], "c": {"z": -0.0, "y": 2.0, "e": 1e-5},
          "\u00e9": "\u00fc", "seed": 18446744073709551615})");
  EXPECT_EQ(CanonicalJson(j),
            R"({"a":[0.10000000000000001,true,null,"x\"y\n"],"b":1,)"
            R"("c":{"e":1.0000000000000001e-05,"y":2,"z":-0},"seed":18446744073709551615,)"
            "\"\xc3\xa9\":\"\xc3\xbc\"}");
}

TEST(CanonicalJson, LayoutKeyOrderAndNumberSpellingDoNotMatter) {
  const nlohmann::json a = nlohmann::json::parse(R"({"x": 2e-05, "y": {"q": [1, 2.50]}})");
  const nlohmann::json b = nlohmann::json::parse("{\n  \"y\": { \"q\": [ 1, 2.5 ] },\n  \"x\": 0.00002\n}");
  EXPECT_EQ(CanonicalJson(a), CanonicalJson(b));
  EXPECT_EQ(CanonicalJson(a), R"({"x":2.0000000000000002e-05,"y":{"q":[1,2.5]}})");
}

}  // namespace
}  // namespace pneumo::model
