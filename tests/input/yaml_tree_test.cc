// The YAML tree reader: what it builds from libyaml's events, and each way it stops.
#include "input/yaml_tree.h"

#include <gtest/gtest.h>

#include <string>

namespace formation {
namespace {

yaml::ParseError FailureOf(const std::string& text, const yaml::Limits* limits = nullptr) {
  yaml::Node root;
  yaml::ParseError error;
  EXPECT_FALSE(yaml::Parse(text, &root, &error, limits)) << text;
  return error;
}

TEST(YamlTree, MapsListsScalarsNullsAndAliasesBuildTheTree) {
  yaml::Node root;
  yaml::ParseError error;
  ASSERT_TRUE(yaml::Parse("a: &x [1, two, ~]\nb: *x\nc: {d: 'e'}\nf:\n", &root, &error));
  ASSERT_TRUE(root.IsMap());
  EXPECT_EQ(root["a"].size(), 3u);
  EXPECT_EQ(root["a"][1].Scalar(), "two");
  EXPECT_TRUE(root["a"][2].IsNull());
  EXPECT_TRUE(root["b"].Is(root["a"]));  // an alias is the anchored node itself
  EXPECT_EQ(root["c"]["d"].Scalar(), "e");
  EXPECT_TRUE(root["f"].IsNull());
  EXPECT_EQ(root["c"].mark().line, 2);
}

TEST(YamlTree, AnEmptyDocumentIsANullAndOnlyTheFirstDocumentIsRead) {
  yaml::Node root;
  yaml::ParseError error;
  ASSERT_TRUE(yaml::Parse("", &root, &error));
  EXPECT_TRUE(root.IsNull());
  ASSERT_TRUE(yaml::Parse("a: 1\n---\nb: 2\n", &root, &error));
  EXPECT_TRUE(root["a"]);
  EXPECT_FALSE(root["b"]);
}

TEST(YamlTree, EachWayToStopSaysWhereAndWhy) {
  const yaml::ParseError bad = FailureOf("a: [1, 2\nb: 3\n");
  EXPECT_FALSE(bad.limit);
  EXPECT_GE(bad.mark.line, 0);
  EXPECT_NE(FailureOf("a: *nowhere\n").problem.find("unknown anchor *nowhere"), std::string::npos);
  const yaml::ParseError recursive = FailureOf("a: &x [1, *x]\n");
  EXPECT_NE(recursive.problem.find("recursive alias"), std::string::npos);
  EXPECT_FALSE(recursive.limit);
  std::string deep;
  for (int i = 0; i < 250; ++i) deep += "[";
  for (int i = 0; i < 250; ++i) deep += "]";
  EXPECT_NE(FailureOf(deep).problem.find("levels deep"), std::string::npos);
}

TEST(YamlTree, LimitsStopTheReadingAtTheFirstValuePastThem) {
  yaml::Limits limits;
  limits.list_key = "followers";
  limits.max_entries = 2;
  limits.max_nodes = 100;
  limits.entries_text = "robots";
  yaml::Node root;
  yaml::ParseError error;
  EXPECT_TRUE(yaml::Parse("followers: [a, b]\nother: [1, 2, 3]\n", &root, &error, &limits));
  const yaml::ParseError entries = FailureOf("followers: [a, b, c]\n", &limits);
  EXPECT_TRUE(entries.limit);
  EXPECT_NE(entries.problem.find("followers: lists more than 2 robots"), std::string::npos);
  EXPECT_EQ(entries.mark.column, 18);  // at the third entry
  limits.max_nodes = 5;
  const yaml::ParseError nodes = FailureOf("a: [1, 2, 3, 4]\n", &limits);
  EXPECT_TRUE(nodes.limit);
  EXPECT_NE(nodes.problem.find("more than 5 values"), std::string::npos);
}

}  // namespace
}  // namespace formation
