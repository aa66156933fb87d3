// The JSON writer (io/json_writer.hpp): summary.json's flat objects render as they always have,
// and nested objects and arrays (`molsph list --json`) are indented to their depth.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <string>

#include "molsph/io/json_writer.hpp"

using namespace molsph;

BOOST_AUTO_TEST_SUITE(json_writer)

// summary.json's shape: scalars, then one nested object of strings (its "parameters").
BOOST_AUTO_TEST_CASE(flat_object_with_one_nested_object) {
  JsonObject inner;
  inner.add("alpha", "0.01");
  JsonObject j;
  j.add("status", "ok").add("t", 0.1).add("steps", 12L).add("resumed", false).add("bad", std::nan(""));
  j.add_object("parameters", inner);
  BOOST_TEST(j.str() ==
             "{\n  \"status\": \"ok\",\n  \"t\": 0.10000000000000001,\n  \"steps\": 12,\n  \"resumed\": false,\n"
             "  \"bad\": null,\n  \"parameters\": {\n    \"alpha\": \"0.01\"\n  }\n}");
}

BOOST_AUTO_TEST_CASE(arrays_and_deeper_nesting) {
  JsonArray choices;
  choices.push("a").push("b\"c");
  JsonObject key;
  key.add("key", "k").add_shortest("default", 0.01).add_null("none").add_array("choices", choices);
  JsonArray keys;
  keys.push(key).push_shortest(1e-6);
  JsonObject j;
  j.add_array("keys", keys).add_array("empty", JsonArray{});
  BOOST_TEST(j.str() ==
             "{\n  \"keys\": [\n    {\n      \"key\": \"k\",\n      \"default\": 0.01,\n      \"none\": null,\n"
             "      \"choices\": [\n        \"a\",\n        \"b\\\"c\"\n      ]\n    },\n    1e-06\n  ],\n"
             "  \"empty\": []\n}");
}

BOOST_AUTO_TEST_SUITE_END()
