#include "flags/flag_set.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace semap::flags {
namespace {

// Help text starts in this column; a longer flag puts it on the next line.
constexpr std::size_t kHelpColumn = 25;

}  // namespace

bool ParsedFlags::Has(const std::string& name) const {
  return std::find(switches.begin(), switches.end(), name) != switches.end();
}

std::string ParsedFlags::Get(const std::string& name, const std::string& fallback) const {
  auto it = values.find(name);
  return it == values.end() ? fallback : it->second;
}

FlagSet& FlagSet::Section(const std::string& title) {
  entries_.push_back({title, {}});
  return *this;
}

FlagSet& FlagSet::Add(const Flag& flag) {
  index_[flag.name] = entries_.size();
  entries_.push_back({"", flag});
  return *this;
}

FlagSet& FlagSet::Footer(const std::string& text) {
  footer_ = text;
  return *this;
}

bool FlagSet::Knows(const std::string& name) const { return index_.contains(name); }

bool FlagSet::IsSwitch(const std::string& name) const {
  auto it = index_.find(name);
  return it != index_.end() && entries_[it->second].flag.value.empty();
}

absl::StatusOr<ParsedFlags> FlagSet::Parse(const std::vector<std::string>& args) const {
  ParsedFlags parsed;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "-h" || arg == "--help") {
      parsed.help = true;
      continue;
    }
    if (arg.size() < 3 || arg.rfind("--", 0) != 0) {
      parsed.positional.push_back(arg);
      continue;
    }
    std::string name = arg.substr(2), value;
    const std::size_t eq = name.find('=');
    const bool inline_value = eq != std::string::npos;
    if (inline_value) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    if (!Knows(name)) return absl::InvalidArgumentError(absl::StrCat("unknown option --", name, " (see --help)"));
    if (IsSwitch(name)) {
      if (inline_value) return absl::InvalidArgumentError(absl::StrCat("--", name, " takes no value"));
      parsed.switches.push_back(name);
      continue;
    }
    if (!inline_value) {
      const int arity = entries_[index_.at(name)].flag.arity;
      if (i + arity >= args.size()) {
        return absl::InvalidArgumentError(
            absl::StrCat("--", name, arity == 1 ? " needs a value" : absl::StrCat(" needs ", arity, " values")));
      }
      for (int k = 0; k < arity; ++k) absl::StrAppend(&value, k ? " " : "", args[++i]);
    }
    parsed.values[name] = value;
  }
  return parsed;
}

std::string FlagSet::Help() const {
  std::string text = head_;
  for (const Entry& entry : entries_) {
    if (!entry.section.empty()) {
      absl::StrAppend(&text, "\n", entry.section, ":\n");
      continue;
    }
    const Flag& f = entry.flag;
    std::string left = absl::StrCat("  --", f.name, f.value.empty() ? "" : " ", f.value);
    std::vector<std::string> lines = absl::StrSplit(f.help, '\n');
    if (!f.fallback.empty()) absl::StrAppend(&lines.back(), "  [", f.fallback, "]");
    if (left.size() + 2 > kHelpColumn) {  // at least two spaces before the help
      absl::StrAppend(&text, left, "\n");
      left.clear();
    }
    for (const std::string& line : lines) {
      left.resize(kHelpColumn, ' ');
      absl::StrAppend(&text, left, line, "\n");
      left.clear();
    }
  }
  if (!footer_.empty()) absl::StrAppend(&text, "\n", footer_);
  return text;
}

}  // namespace semap::flags
