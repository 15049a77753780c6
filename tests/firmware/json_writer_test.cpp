#include "sensor_core/json_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

namespace bionic::firmware {
namespace {

TEST(JsonWriter, WritesCompactObjects) {
  JsonWriter json;
  json.BeginObject().Key("ok").Bool(true).Key("n").Int(-42).Key("x").Null();
  json.Key("inner").BeginObject().Key("s").String("a").EndObject();
  json.EndObject();
  EXPECT_EQ(json.str(), R"({"ok":true,"n":-42,"x":null,"inner":{"s":"a"}})");
}

TEST(JsonWriter, WritesArraysOfValuesAndObjects) {
  JsonWriter json;
  json.BeginObject().Key("empty").BeginArray().EndArray();
  json.Key("list").BeginArray().Int(1).String("two").Null();
  json.BeginObject().Key("k").Int(3).EndObject().BeginObject().EndObject();
  json.EndArray().Key("after").Bool(false).EndObject();
  EXPECT_EQ(json.str(), R"({"empty":[],"list":[1,"two",null,{"k":3},{}],"after":false})");
}

TEST(JsonWriter, FixedUsesExactlyTheRequestedDecimals) {
  JsonWriter json;
  json.BeginObject();
  json.Key("a").Fixed(0.332335, 3);
  json.Key("b").Fixed(2650.0, 2);
  json.Key("c").Fixed(120.4, 0);
  json.Key("d").Fixed(-5.25, 1);
  json.EndObject();
  EXPECT_EQ(json.str(), R"({"a":0.332,"b":2650.00,"c":120,"d":-5.2})");
}

TEST(JsonWriter, NegativeZeroIsZeroAndNonFiniteIsNull) {
  JsonWriter json;
  json.BeginObject();
  json.Key("a").Fixed(-0.04, 1);
  json.Key("b").Fixed(-0.0, 0);
  json.Key("c").Fixed(std::nan(""), 2);
  json.Key("d").Fixed(std::numeric_limits<double>::infinity(), 2);
  json.Key("e").Fixed(1e300, 2);
  json.EndObject();
  EXPECT_EQ(json.str(), R"({"a":0.0,"b":0,"c":null,"d":null,"e":null})");
}

TEST(JsonWriter, EscapesStringsIntoPrintableAscii) {
  const std::string nasty = std::string("q\"b\\n\nr\rt\t") + '\x01' + "\xc3\xa9" + '\x7f';
  JsonWriter json;
  json.String(nasty);
  for (char c : json.str()) {
    EXPECT_TRUE(c >= 0x20 && c <= 0x7E) << static_cast<int>(c);
  }
  EXPECT_EQ(json.str(), R"("q\"b\\n\nr\rt\t\u0001\u00C3\u00A9\u007F")");
  // A JSON parser gets the ASCII characters back exactly.
  EXPECT_EQ(nlohmann::json::parse(json.str()).get<std::string>().substr(0, 10),
            nasty.substr(0, 10));
}

}  // namespace
}  // namespace bionic::firmware
