#include "flags/flag_set.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace semap::flags {
namespace {

using ::testing::HasSubstr;

FlagSet Example() {
  FlagSet f("usage: tool [options] WORD\n");
  f.Section("options")
      .Add({"count", "N", "how many", "3"})
      .Add({"a-rather-long-flag-name", "VALUE", "first line\nsecond line", "x"})
      .Add({"quiet", "", "say nothing", ""});
  return f;
}

TEST(FlagSet, ParsesValuesSwitchesAndWordsInEitherForm) {
  absl::StatusOr<ParsedFlags> parsed = Example().Parse({"word", "--count", "5", "--quiet", "--count=7", "more"});
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_EQ(parsed->Get("count", ""), "7");  // the last one given
  EXPECT_TRUE(parsed->Has("quiet"));
  EXPECT_EQ(parsed->positional, (std::vector<std::string>{"word", "more"}));
  EXPECT_EQ(parsed->Get("a-rather-long-flag-name", "none"), "none");
  EXPECT_TRUE(Example().Parse({"-h"})->help);
}

TEST(FlagSet, ErrorsNameTheFlag) {
  EXPECT_THAT(std::string(Example().Parse({"--colour", "red"}).status().message()), HasSubstr("unknown option --colour"));
  EXPECT_THAT(std::string(Example().Parse({"--count"}).status().message()), HasSubstr("--count needs a value"));
  EXPECT_THAT(std::string(Example().Parse({"--quiet=yes"}).status().message()), HasSubstr("--quiet takes no value"));
}

TEST(FlagSet, HelpIsGeneratedFromTheDeclarations) {
  const std::string help = Example().Help();
  EXPECT_THAT(help, HasSubstr("usage: tool [options] WORD\n\noptions:\n"));
  EXPECT_THAT(help, HasSubstr("  --count N              how many  [3]\n"));
  // A long flag puts its help on the next lines, the default after the last one.
  EXPECT_THAT(help, HasSubstr("  --a-rather-long-flag-name VALUE\n                         first line\n"
                              "                         second line  [x]\n"));
  EXPECT_THAT(help, HasSubstr("  --quiet                say nothing\n"));
}

}  // namespace
}  // namespace semap::flags
