// Places in JSON text: each pointer's key or element found where nlohmann writes it, and the
// second of two equal keys in one object.

#include "repmon/experiments/json_locate.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>
#include <string>

namespace repmon::experiments {
namespace {

TEST(FindPointer, FindsKeysElementsAndTheRoot) {
  const std::string text =
      "{\n  \"a\": {\"b\": [10, {\"c\": true}], \"s\": \"x\\\"b\\\": 1\"},\n  \"b\": null\n}";
  EXPECT_EQ(FindPointer(text, ""), 0U);
  EXPECT_EQ(FindPointer(text, "/a"), text.find("\"a\""));
  EXPECT_EQ(FindPointer(text, "/a/b"), text.find("\"b\""));
  EXPECT_EQ(FindPointer(text, "/a/b/0"), text.find("10"));
  EXPECT_EQ(FindPointer(text, "/a/b/1"), text.find("{\"c\""));
  EXPECT_EQ(FindPointer(text, "/a/b/1/c"), text.find("\"c\""));
  // The "b" inside the string value is text, not a key: the root's "b" is the one on line 3.
  EXPECT_EQ(FindPointer(text, "/b"), text.find("\"b\": null"));
  EXPECT_FALSE(FindPointer(text, "/a/b/2"));
  EXPECT_FALSE(FindPointer(text, "/c"));
  EXPECT_FALSE(FindPointer(text, "/a/s/0"));
}

TEST(FindPointer, ReadsEscapedTokensAndKeys) {
  const std::string text = R"({"a/b": 1, "m~n": 2, "q\"t": 3, "tab\t": 4})";
  EXPECT_EQ(FindPointer(text, "/a~1b"), text.find("\"a/b\""));
  EXPECT_EQ(FindPointer(text, "/m~0n"), text.find("\"m~n\""));
  EXPECT_EQ(FindPointer(text, "/q\"t"), text.find("\"q\\\"t\""));
  EXPECT_EQ(FindPointer(text, "/tab\t"), text.find("\"tab\\t\""));
}

TEST(FindPointer, StopsQuietlyWhereTheTextBreaks) {
  EXPECT_FALSE(FindPointer("{\"a\": [1, 2", "/b"));
  EXPECT_EQ(FindPointer("{\"a\": [1, 2", "/a/1"), 10U);
  EXPECT_FALSE(FindPointer("", "/a"));
}

/// A random document of objects, arrays and scalars, `depth` levels at most.
nlohmann::json RandomDocument(std::mt19937& draw, int depth) {
  std::uniform_int_distribution<int> kind(depth > 0 ? 0 : 2, 5), count(0, 4);
  switch (kind(draw)) {
    case 0: {
      nlohmann::json object = nlohmann::json::object();
      for (int k = count(draw); k > 0; --k) {
        object["k" + std::to_string(draw() % 7) + (draw() % 3 == 0 ? "/~" : "")] =
            RandomDocument(draw, depth - 1);
      }
      return object;
    }
    case 1: {
      nlohmann::json array = nlohmann::json::array();
      for (int k = count(draw); k > 0; --k) array.push_back(RandomDocument(draw, depth - 1));
      return array;
    }
    case 2:
      return static_cast<double>(draw() % 1000) / 8.0;
    case 3:
      return "s\"{[" + std::to_string(draw() % 100) + "]}\"";
    case 4:
      return draw() % 2 == 0;
    default:
      return nullptr;
  }
}

// Every value of random documents, written compact and indented, is found where nlohmann wrote
// it: a member by its key (then ": " or ":" and the value), an element by the value itself.
TEST(FindPointer, AgreesWithNlohmannOnRandomDocuments) {
  std::mt19937 draw(20261225);
  long checked = 0;
  for (int doc = 0; doc < 1000; ++doc) {
    const nlohmann::json json = RandomDocument(draw, 4);
    for (const int indent : {-1, 2}) {
      const std::string text = json.dump(indent);
      const nlohmann::json leaves = json.flatten();
      for (const auto& item : leaves.items()) {
        const std::string pointer_text = item.key();
        const nlohmann::json::json_pointer pointer(pointer_text);
        if (pointer.empty()) continue;
        const auto at = FindPointer(text, pointer_text);
        ASSERT_TRUE(at) << pointer_text << " in " << text;
        const std::string value = json.at(pointer).dump(indent);  // flatten() nulls {} and []
        if (json.at(pointer.parent_pointer()).is_object()) {
          const std::string key = nlohmann::json(pointer.back()).dump() + (indent < 0 ? ":" : ": ");
          EXPECT_EQ(text.substr(*at, key.size() + value.size()), key + value) << pointer_text;
        } else {
          EXPECT_EQ(text.substr(*at, value.size()), value) << pointer_text;
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(FindDuplicateKey, FindsTheSecondOfTwoEqualKeysInOneObject) {
  const std::string text = R"({"a": {"x": 1, "y": 2}, "b": [{"x": 1}, {"x": 2}], "a": 3})";
  EXPECT_EQ(FindDuplicateKey(text), text.rfind("\"a\""));
  // The same key in different objects, or as a string value, is no duplicate.
  EXPECT_FALSE(FindDuplicateKey(R"({"a": {"a": "a"}, "b": [{"a": 1}, {"a": 2}]})"));
  const std::string nested = R"({"a": [{"x": 1, "y": {"z": 1, "z": 2}}]})";
  EXPECT_EQ(FindDuplicateKey(nested), nested.rfind("\"z\""));
}

TEST(WithLineOfPointer, PlacesAKeyOfTheFileAndLeavesOtherRefusals) {
  const std::string text = "{\n  \"a\": 1,\n    \"b\": {\"c\": 2}\n}";
  const InputError placed = WithLineOfPointer(
      InputError("bad", ErrorPlace::Pointer("f.json", "/x, /b/c")), "f.json", text);
  EXPECT_STREQ(placed.what(), "f.json:3:11: /x, /b/c: bad");
  // Another file, no key of the text, a place with a line already: unchanged.
  for (const ErrorPlace& where :
       {ErrorPlace::Pointer("g.json", "/a"), ErrorPlace::Pointer("f.json", "/zz"),
        ErrorPlace::File("f.json")}) {
    EXPECT_STREQ(WithLineOfPointer(InputError("bad", where), "f.json", text).what(),
                 InputError("bad", where).what());
  }
  EXPECT_STREQ(
      WithLineOfPointer(InputError("bad", ErrorPlace::Pointer("f.json", "/")), "f.json", text)
          .what(),
      "f.json:1:1: /: bad");
}

}  // namespace
}  // namespace repmon::experiments
