#ifndef SEMAP_FLAGS_FLAG_SET_H_
#define SEMAP_FLAGS_FLAG_SET_H_

#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace semap::flags {

// One command-line option: `--name VALUE` (or `--name=VALUE`), or a bare `--name` switch
// when `value` is empty.
struct Flag {
  std::string name;      // without the dashes
  std::string value;     // what the value is, e.g. "N" or "HOST:PORT"; empty: a switch
  std::string help;      // one or more lines ('\n')
  std::string fallback;  // the default, shown as [fallback]; empty: none shown
  int arity = 1;         // words the value takes (`--near X Y R`: 3), kept joined by spaces
};

// What a command line said.
struct ParsedFlags {
  std::map<std::string, std::string> values;  // the last value of each flag given
  std::vector<std::string> switches;          // switches given, in order
  std::vector<std::string> positional;        // words that are not flags, in order
  bool help = false;                          // -h or --help
  bool Has(const std::string& name) const;
  std::string Get(const std::string& name, const std::string& fallback) const;
};

// The one flag parser of semap's binaries (server, agent, eval, CLI): each declares its
// flags here once, and both parsing and --help come from that declaration, so the help
// lists exactly the flags there are, with their defaults.
class FlagSet {
 public:
  // `head`: the usage line and whatever text goes before the flags (commands, sources).
  explicit FlagSet(std::string head) : head_(std::move(head)) {}

  // Starts a titled group of flags in the help ("options", "sim options").
  FlagSet& Section(const std::string& title);
  FlagSet& Add(const Flag& flag);
  // Text printed after the flags.
  FlagSet& Footer(const std::string& text);

  bool Knows(const std::string& name) const;
  bool IsSwitch(const std::string& name) const;
  // INVALID_ARGUMENT naming an unknown flag, a switch given a value, or a flag missing
  // its value.
  absl::StatusOr<ParsedFlags> Parse(const std::vector<std::string>& args) const;
  std::string Help() const;

 private:
  struct Entry {
    std::string section;  // non-empty: a section title, not a flag
    Flag flag;
  };
  std::string head_, footer_;
  std::vector<Entry> entries_;
  std::map<std::string, std::size_t> index_;  // flag name -> entries_
};

}  // namespace semap::flags

#endif  // SEMAP_FLAGS_FLAG_SET_H_
