// The tools' one JSON writer (core/json.hpp): no nan or inf ever reaches the output.
#include "firmware/core/json.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace {

TEST(Json, NumbersThatAreNotFiniteAreNull) {
  EXPECT_EQ(mimic::json_number(1.23456, 2), "1.23");
  EXPECT_EQ(mimic::json_number(std::numeric_limits<double>::quiet_NaN(), 2), "null");
  EXPECT_EQ(mimic::json_number(std::numeric_limits<double>::infinity(), 2), "null");
  EXPECT_EQ(mimic::json_number(-std::numeric_limits<double>::infinity(), 2), "null");
  EXPECT_EQ(mimic::json_number(std::nullopt, 2), "null");
}

TEST(Json, ObjectsAndArraysInOrderStringsEscaped) {
  const std::string s = mimic::JsonObject()
                            .integer("n", -3)
                            .number("x", std::nan(""), 3)
                            .boolean("ok", true)
                            .string("name", "a\"b\\c\n\x01")
                            .null("none")
                            .raw("list", mimic::JsonArray().integer(1).integer(2).str())
                            .str();
  EXPECT_EQ(s,
            "{\"n\": -3, \"x\": null, \"ok\": true, \"name\": \"a\\\"b\\\\c\\n\\u0001\", "
            "\"none\": null, \"list\": [1, 2]}");
}

}  // namespace
