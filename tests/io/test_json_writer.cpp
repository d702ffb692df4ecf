// The JSON writer: each layout's separators and indentation exactly (the analyze JSON is a
// contract down to its bytes), escaping, numbers, and a splice of compact members.
#include <cmath>
#include <gtest/gtest.h>

#include "rwtacho/io/json_writer.hpp"

using rwtacho::io::JsonWriter;
using Layout = JsonWriter::Layout;

TEST(JsonWriter, LinesInlineAndCompactLayouts) {
  JsonWriter w;
  w.beginObject(Layout::Lines);
  w.member("tool", "x");
  w.memberInteger("n", -3);
  w.key("inline");
  w.beginObject(Layout::Inline);
  w.memberBool("a", true);
  w.key("names");
  w.beginArray(Layout::Compact);
  w.string("p");
  w.string("q");
  w.endArray();
  w.endObject();
  w.key("rows");
  w.beginArray(Layout::Lines);
  w.beginObject(Layout::Inline);
  w.memberNumber("e", 0.5);
  w.endObject();
  w.beginObject(Layout::Inline);
  w.key("z");
  w.null();
  w.endObject();
  w.endArray();
  w.key("none");
  w.beginArray(Layout::Lines);
  w.endArray();
  w.endObject();
  EXPECT_TRUE(w.complete());
  EXPECT_EQ(w.text(),
            "{\n"
            "  \"tool\": \"x\",\n"
            "  \"n\": -3,\n"
            "  \"inline\": {\"a\": true, \"names\": [\"p\",\"q\"]},\n"
            "  \"rows\": [\n"
            "    {\"e\": 0.5},\n"
            "    {\"z\": null}\n"
            "  ],\n"
            "  \"none\": []\n"
            "}");
}

TEST(JsonWriter, AnEmptyLinesContainerCanEndOnItsOwnLine) {
  JsonWriter w;
  w.beginObject(Layout::Lines);
  w.key("diagnosis");
  w.beginArray(Layout::Lines);
  w.endOnItsOwnLine();
  w.endArray();
  w.endObject();
  EXPECT_EQ(w.text(), "{\n  \"diagnosis\": [\n  ]\n}");
}

TEST(JsonWriter, ASpliceUsesItsSeparatorsAfterItsFirstMember) {
  JsonWriter w;
  w.beginObject(Layout::Inline);
  w.memberBool("accepted", false);
  w.beginSplice(Layout::Compact);
  w.key("params");
  w.beginObject(Layout::Compact);
  w.memberNumber("p", 0.25);
  w.memberNumber("q", 1e-12);
  w.endObject();
  w.key("units");
  w.beginObject(Layout::Compact);
  w.endObject();
  w.endSplice();
  w.member("evidence", "e");
  w.endObject();
  EXPECT_EQ(w.text(), "{\"accepted\": false, \"params\":{\"p\":0.25,\"q\":1e-12},\"units\":{}, \"evidence\": \"e\"}");
}

TEST(JsonWriter, StringsAreEscapedAndNonFiniteNumbersAreNull) {
  EXPECT_EQ(JsonWriter::quote("a\"b\\c\nd\te\x01"), "\"a\\\"b\\\\c\\nd\\u0009e\\u0001\"");
  EXPECT_EQ(JsonWriter::quote("deg \xc2\xb0"), "\"deg \xc2\xb0\"");  // UTF-8 passes through
  EXPECT_EQ(JsonWriter::formatNumber(NAN), "null");
  EXPECT_EQ(JsonWriter::formatNumber(INFINITY), "null");
  EXPECT_EQ(JsonWriter::formatNumber(1.0 / 3.0), "0.3333333333");
  EXPECT_EQ(JsonWriter::formatNumber(1234567.0), "1234567");
  JsonWriter w;
  w.beginArray(Layout::Compact);
  w.number(-INFINITY);
  w.integer(42);
  w.endArray();
  EXPECT_EQ(w.text(), "[null,42]");
}

TEST(JsonWriterDeathTest, MisuseIsNamed) {
  EXPECT_DEATH(
      {
        JsonWriter w;
        w.beginObject(Layout::Compact);
        w.integer(1);
      },
      "a value in an object where a key is due");
  EXPECT_DEATH(
      {
        JsonWriter w;
        w.beginArray(Layout::Compact);
        w.endObject();
      },
      "endObject without a matching beginObject");
  EXPECT_DEATH(
      {
        JsonWriter w;
        w.integer(1);
        w.integer(2);
      },
      "a second value at the top level");
}
