#include "tools/lucent/usage.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace lucent::tools {

namespace {

// Edits from a to b: insertions, deletions, substitutions and swaps of
// neighbours (the optimal string alignment distance).
int edits(const std::string& a, const std::string& b) {
  const size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1, 0));
  for (size_t i = 0; i <= n; ++i) d[i][0] = int(i);
  for (size_t j = 0; j <= m; ++j) d[0][j] = int(j);
  for (size_t i = 1; i <= n; ++i)
    for (size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

std::string joined(const std::vector<std::string>& words) {
  std::string out;
  for (size_t i = 0; i < words.size(); ++i) out += (i ? ", " : "") + words[i];
  return out;
}

// The text of a number CLI11 was given: whole, or with a fraction, and
// nothing after it.
bool parseNumber(const std::string& text, double& value, bool whole) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text[0]))) return false;
  char* end = nullptr;
  errno = 0;
  if (whole) {
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (errno != 0 || *end != '\0') return false;
    value = double(v);
    return true;
  }
  value = std::strtod(text.c_str(), &end);
  return errno == 0 && *end == '\0' && std::isfinite(value);
}

std::string numberText(double v) {
  std::string s = std::to_string(v);
  // 0.010000 -> 0.01, 10000.000000 -> 10000
  s.erase(s.find_last_not_of('0') + 1);
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

CLI::Validator rangeValidator(double lo, double hi, bool whole) {
  const std::string range = numberText(lo) + " to " + numberText(hi);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = 0;
        if (!parseNumber(text, v, whole)) return std::string(whole ? "expected a whole number" : "expected a number") + ", got '" + text + "'";
        if (!(v >= lo && v <= hi)) return "expected " + range + ", got " + text;
        return {};
      },
      range);
}

}  // namespace

std::string nearest(const std::string& word, const std::vector<std::string>& names) {
  const int allowed = word.size() <= 4 ? 1 : word.size() <= 8 ? 2 : 3;
  std::string best;
  int best_edits = allowed + 1;
  for (const std::string& name : names) {
    const int e = edits(word, name);
    if (e < best_edits) best_edits = e, best = name;
  }
  return best;
}

std::string didYouMean(const std::string& word, const std::vector<std::string>& names) {
  const std::string near = nearest(word, names);
  return near.empty() ? "" : " (did you mean " + near + "?)";
}

std::string unknownWord(const std::string& what, const std::string& word, const std::vector<std::string>& names) {
  return "unknown " + what + " '" + word + "'" + didYouMean(word, names) + "; one of: " + joined(names);
}

CLI::Validator wholeIn(long long lo, long long hi) { return rangeValidator(double(lo), double(hi), true); }
CLI::Validator numberIn(double lo, double hi) { return rangeValidator(lo, hi, false); }

CLI::Validator oneOf(const std::vector<std::string>& words) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        if (std::find(words.begin(), words.end(), text) != words.end()) return {};
        return "expected one of " + joined(words) + ", got '" + text + "'" + didYouMean(text, words);
      },
      "{" + joined(words) + "}");
}

CLI::Validator pngPath() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::string end = text.size() >= 4 ? text.substr(text.size() - 4) : "";
        std::transform(end.begin(), end.end(), end.begin(), [](unsigned char c) { return char(std::tolower(c)); });
        if (end == ".png") return {};
        return "'" + text + "' must end in .png (lucent writes PNG files)";
      },
      "PNG");
}

std::string seeHelp(const std::string& sub) {
  return " (see `lucent " + (sub.empty() ? std::string() : sub + " ") + "--help`)";
}

std::string usageLine(const CLI::ParseError& e, const CLI::App& app, const CLI::App* where,
                      const std::vector<std::string>& args) {
  std::vector<std::string> subs;
  for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; })) subs.push_back(s->get_name());
  if (!where) {
    // Nothing was taken for a command: the first word says why.
    if (args.empty()) return "a command is required: " + joined(subs) + seeHelp("");
    const std::string& first = args[0];
    if (first.size() > 1 && first[0] == '-') {
      const std::string name = first.substr(0, first.find('='));
      return "unknown option '" + name + "'" + didYouMean(name, {"--help", "--version"}) + seeHelp("");
    }
    if (std::find(subs.begin(), subs.end(), first) == subs.end())
      return "unknown command '" + first + "'" + didYouMean(first, subs) + "; one of: " + joined(subs) + seeHelp("");
    return std::string(e.what()) + seeHelp("");
  }
  const std::string sub = where->get_name();
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
    const std::vector<std::string> extra = where->remaining();
    std::vector<std::string> options;
    for (const CLI::Option* o : where->get_options()) {
      for (const std::string& l : o->get_lnames()) options.push_back("--" + l);
      for (const std::string& s : o->get_snames()) options.push_back("-" + s);
    }
    for (const std::string& word : extra)
      if (word.size() > 1 && word[0] == '-' && !std::isdigit(static_cast<unsigned char>(word[1]))) {
        const std::string name = word.substr(0, word.find('='));
        return "unknown option '" + name + "'" + didYouMean(name, options) + seeHelp(sub);
      }
    if (!extra.empty()) return "unexpected argument '" + extra.front() + "'" + seeHelp(sub);
  }
  return std::string(e.what()) + seeHelp(sub);
}

}  // namespace lucent::tools
