// Command-line parsing for skeletonlab: option specs, the parsed arguments, and
// the value syntaxes of the README's "Command line" (ids "3,5,8", branches
// "3-5", vectors "x,y,z"). Every malformed input throws UsageError, which the
// program turns into exit status 2 with the message.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace skeletonlab::cli {

// A usage error: a bad command line, option value, recipe or local file.
class UsageError : public std::runtime_error {
 public:
  explicit UsageError(const std::string& message) : std::runtime_error(message) {}
};

struct OptionSpec {
  std::string name;   // without the dashes: "nodes"
  std::string value;  // placeholder of the value ("IDS"); empty for a flag
  std::string help;
  bool repeatable = false;  // values accumulate; otherwise given at most once
};

class ParsedArgs {
 public:
  std::vector<std::string> positionals;

  bool Has(const std::string& name) const { return values_.count(name) > 0; }
  // The value of a single-valued option (REQUIRES: Has(name)).
  const std::string& Get(const std::string& name) const { return values_.at(name).front(); }
  std::optional<std::string> Find(const std::string& name) const;
  // Every value of a repeatable option, in order.
  std::vector<std::string> All(const std::string& name) const;
  // Options in command-line order, as (name, value); flags have value "true".
  const std::vector<std::pair<std::string, std::string>>& ordered() const { return ordered_; }

  void Add(const std::string& name, const std::string& value);

 private:
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::pair<std::string, std::string>> ordered_;
};

// Parses `args` (no program or command name) against `specs`: "--name VALUE",
// "--name=VALUE", flags "--name"; a lone "--" ends the options; everything
// else is a positional ("-" included). `what` names the command in errors.
ParsedArgs ParseArgs(const std::vector<std::string>& args, const std::vector<OptionSpec>& specs,
                     const std::string& what);

// "--name VALUE  help" lines, aligned.
std::string FormatOptions(const std::vector<OptionSpec>& specs);

// Value syntaxes. `what` names the option in errors ("--nodes").
std::uint64_t ParseId(const std::string& s, const std::string& what);
std::vector<std::uint64_t> ParseIds(const std::string& s, const std::string& what);
std::uint64_t ParseUint(const std::string& s, const std::string& what);
double ParseDouble(const std::string& s, const std::string& what);
bool ParseBool(const std::string& s, const std::string& what);
// "x,y,z" (exactly `n` finite numbers).
std::vector<double> ParseNumbers(const std::string& s, std::size_t n, const std::string& what);
// A branch reference "3-5" (also "3,5"), as (a, b) with a < b.
std::pair<std::uint64_t, std::uint64_t> ParseLink(const std::string& s, const std::string& what);
// "3-5,7-9"; a lone "3,5" is one link.
std::vector<std::pair<std::uint64_t, std::uint64_t>> ParseLinks(const std::string& s,
                                                                const std::string& what);
// Case-insensitive match against `names` ("keep-a" also matches KEEP_A).
// Returns the index.
std::size_t ParseChoice(const std::string& s, const std::vector<std::string>& names,
                        const std::string& what);

}  // namespace skeletonlab::cli
