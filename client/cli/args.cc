#include "args.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace skeletonlab::cli {

std::optional<std::string> ParsedArgs::Find(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second.front();
}

std::vector<std::string> ParsedArgs::All(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

void ParsedArgs::Add(const std::string& name, const std::string& value) {
  values_[name].push_back(value);
  ordered_.emplace_back(name, value);
}

ParsedArgs ParseArgs(const std::vector<std::string>& args, const std::vector<OptionSpec>& specs,
                     const std::string& what) {
  ParsedArgs out;
  bool options_done = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (options_done || a.size() < 2 || a[0] != '-' || a[1] != '-') {
      if (!options_done && a.size() >= 2 && a[0] == '-' && !std::isdigit(static_cast<unsigned char>(a[1])) &&
          a[1] != '.')
        throw UsageError(what + ": unknown option " + a + " (options start with --; see --help)");
      out.positionals.push_back(a);
      continue;
    }
    if (a == "--") {
      options_done = true;
      continue;
    }
    std::string name = a.substr(2);
    std::optional<std::string> inline_value;
    if (std::size_t eq = name.find('='); eq != std::string::npos) {
      inline_value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    auto spec = std::find_if(specs.begin(), specs.end(),
                             [&](const OptionSpec& s) { return s.name == name; });
    if (spec == specs.end())
      throw UsageError(what + ": unknown option --" + name + " (see " + what + " --help)");
    if (!spec->repeatable && out.Has(name))
      throw UsageError(what + ": --" + name + " is given twice");
    if (spec->value.empty()) {
      if (inline_value)
        out.Add(name, ParseBool(*inline_value, "--" + name) ? "true" : "false");
      else
        out.Add(name, "true");
      continue;
    }
    if (inline_value) {
      out.Add(name, *inline_value);
    } else {
      if (i + 1 >= args.size())
        throw UsageError(what + ": --" + name + " needs a value (" + spec->value + ")");
      out.Add(name, args[++i]);
    }
  }
  return out;
}

std::string FormatOptions(const std::vector<OptionSpec>& specs) {
  std::vector<std::string> heads;
  std::size_t width = 0;
  for (const OptionSpec& s : specs) {
    std::string h = "  --" + s.name + (s.value.empty() ? "" : " " + s.value);
    width = std::max(width, h.size());
    heads.push_back(h);
  }
  std::string out;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    out += heads[i] + std::string(width + 2 - heads[i].size(), ' ') + specs[i].help + "\n";
  }
  return out;
}

namespace {

std::string Trim(const std::string& s) {
  std::size_t b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  std::size_t e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t i = 0;
  for (;;) {
    std::size_t j = s.find(sep, i);
    out.push_back(Trim(s.substr(i, j == std::string::npos ? std::string::npos : j - i)));
    if (j == std::string::npos) break;
    i = j + 1;
  }
  return out;
}

std::string Normalize(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '_' ? '-' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

std::uint64_t ParseUint(const std::string& raw, const std::string& what) {
  std::string s = Trim(raw);
  if (s.empty() || !std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
    throw UsageError(what + ": '" + raw + "' is not a non-negative whole number");
  errno = 0;
  unsigned long long v = std::strtoull(s.c_str(), nullptr, 10);
  if (errno == ERANGE) throw UsageError(what + ": '" + raw + "' is too large");
  return v;
}

std::uint64_t ParseId(const std::string& s, const std::string& what) {
  try {
    return ParseUint(s, what);
  } catch (const UsageError&) {
    throw UsageError(what + ": '" + s + "' is not a node id (ids are whole numbers >= 0)");
  }
}

std::vector<std::uint64_t> ParseIds(const std::string& s, const std::string& what) {
  if (Trim(s).empty()) throw UsageError(what + ": needs node ids, such as 3,5,8");
  std::vector<std::uint64_t> out;
  for (const std::string& item : Split(s, ',')) out.push_back(ParseId(item, what));
  return out;
}

double ParseDouble(const std::string& raw, const std::string& what) {
  std::string s = Trim(raw);
  char* end = nullptr;
  errno = 0;
  double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size())
    throw UsageError(what + ": '" + raw + "' is not a number");
  if (!std::isfinite(v) || errno == ERANGE)
    throw UsageError(what + ": '" + raw + "' is not a finite number");
  return v;
}

bool ParseBool(const std::string& raw, const std::string& what) {
  std::string s = Normalize(Trim(raw));
  if (s == "true" || s == "1" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "0" || s == "no" || s == "off") return false;
  throw UsageError(what + ": '" + raw + "' is not true or false");
}

std::vector<double> ParseNumbers(const std::string& s, std::size_t n, const std::string& what) {
  std::vector<std::string> parts = Split(s, ',');
  if (parts.size() != n)
    throw UsageError(what + ": needs " + std::to_string(n) + " numbers separated by commas, got '" +
                     s + "'");
  std::vector<double> out;
  for (const std::string& p : parts) out.push_back(ParseDouble(p, what));
  return out;
}

std::pair<std::uint64_t, std::uint64_t> ParseLink(const std::string& raw, const std::string& what) {
  std::string s = Trim(raw);
  char sep = s.find('-') != std::string::npos ? '-' : ',';
  std::vector<std::string> parts = Split(s, sep);
  if (parts.size() != 2)
    throw UsageError(what + ": '" + raw + "' is not a branch reference A-B (two linked node ids)");
  std::uint64_t a = ParseId(parts[0], what), b = ParseId(parts[1], what);
  if (a == b) throw UsageError(what + ": '" + raw + "' names the same node twice");
  return a < b ? std::pair{a, b} : std::pair{b, a};
}

std::vector<std::pair<std::uint64_t, std::uint64_t>> ParseLinks(const std::string& raw,
                                                                const std::string& what) {
  std::string s = Trim(raw);
  if (s.empty()) throw UsageError(what + ": needs branch references such as 3-5,7-9");
  if (s.find('-') == std::string::npos) return {ParseLink(s, what)};
  std::vector<std::pair<std::uint64_t, std::uint64_t>> out;
  for (const std::string& item : Split(s, ',')) out.push_back(ParseLink(item, what));
  return out;
}

std::size_t ParseChoice(const std::string& s, const std::vector<std::string>& names,
                        const std::string& what) {
  std::string n = Normalize(Trim(s));
  for (std::size_t i = 0; i < names.size(); ++i)
    if (Normalize(names[i]) == n) return i;
  std::string list;
  for (const std::string& name : names) list += (list.empty() ? "" : ", ") + name;
  throw UsageError(what + ": '" + s + "' is not one of " + list);
}

}  // namespace skeletonlab::cli
