#include "io/json_writer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using mpspd::io::Json;

TEST(JsonWriter, NestedObjectsKeepInsertionOrder) {
  Json j;
  j["name"] = "dam break";
  j["steps"] = 1200;
  j["ok"] = true;
  j["bodies"]["fluid"]["particles"] = 8000;
  j["bodies"]["walls"]["particles"] = 3000;
  j["times"] = Json::array();
  j["times"].push_back(0.5);
  j["times"].push_back(0.25);
  j["empty"] = Json::object();
  EXPECT_EQ(j.dump(2), R"({
  "name": "dam break",
  "steps": 1200,
  "ok": true,
  "bodies": {
    "fluid": {
      "particles": 8000
    },
    "walls": {
      "particles": 3000
    }
  },
  "times": [
    0.5,
    0.25
  ],
  "empty": {}
}
)");
  EXPECT_EQ(j["bodies"].dump(0), R"({"fluid":{"particles":8000},"walls":{"particles":3000}})");
}

TEST(JsonWriter, NumbersRoundTripAndNonFiniteIsNull) {
  Json j;
  j["third"] = 1.0 / 3.0;
  j["small"] = 1e-300;
  j["nan"] = std::nan("");
  j["inf"] = std::numeric_limits<double>::infinity();
  j["count"] = std::size_t(123456789012);
  const std::string s = j.dump(0);
  EXPECT_EQ(s, R"({"third":0.3333333333333333,"small":1e-300,"nan":null,"inf":null,"count":123456789012})");
  EXPECT_EQ(std::stod("0.3333333333333333"), 1.0 / 3.0);
}

TEST(JsonWriter, StringsAreEscaped) {
  Json j;
  j["text"] = std::string("a \"quoted\" \\ path\nnew\tline\x01");
  EXPECT_EQ(j.dump(0), R"({"text":"a \"quoted\" \\ path\nnew\tline\u0001"})");
}

TEST(JsonWriter, CopiesAreDeep) {
  Json summary, body;
  summary["bodies"] = Json::array();
  body["name"] = "fluid";
  summary["bodies"].push_back(body);
  body["name"] = "walls";  // reusing the value must not change what was pushed
  summary["bodies"].push_back(body);
  EXPECT_EQ(summary.dump(0), R"({"bodies":[{"name":"fluid"},{"name":"walls"}]})");
}

TEST(JsonWriter, ReassigningAMemberReplacesIt) {
  Json j;
  j["a"] = 1;
  j["a"] = "x";
  EXPECT_EQ(j.dump(0), R"({"a":"x"})");
}
