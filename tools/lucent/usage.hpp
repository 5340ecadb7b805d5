#pragma once
// Usage errors on one line (docs/architecture.md, "Errors and exit codes"):
// the word that was wrong, named, with the nearest right one where one is
// near, and where the help is. The validators below give CLI11 options
// those messages ("--frames: expected a whole number, got 'abc'").
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace lucent::tools {

// The name in `names` nearest to `word` by edits (insertions, deletions,
// substitutions, swaps of neighbours), where it is near: at most 1 edit in
// a word of up to 4 letters, 2 up to 8, 3 past that. Empty where none is.
std::string nearest(const std::string& word, const std::vector<std::string>& names);

// " (did you mean NAME?)" for the nearest name, or "".
std::string didYouMean(const std::string& word, const std::vector<std::string>& names);

// "unknown WHAT 'word' (did you mean NAME?); one of: a, b, c".
std::string unknownWord(const std::string& what, const std::string& word, const std::vector<std::string>& names);

// A whole number in [lo, hi]; "expected a whole number, got 'x'" or
// "expected lo to hi, got x".
CLI::Validator wholeIn(long long lo, long long hi);
// A number in [lo, hi], likewise ("expected a number, got 'x'").
CLI::Validator numberIn(double lo, double hi);
// One of the words (numbers too, as written): "expected one of a, b, got
// 'x' (did you mean a?)".
CLI::Validator oneOf(const std::vector<std::string>& words);
// A path that ends in .png (any case): lucent writes PNG only.
CLI::Validator pngPath();

// The line that a parse error prints after "lucent: ", for the subcommand
// it happened in (`where`: null for the command itself): the message, and
// "(see `lucent SUB --help`)".
std::string usageLine(const CLI::ParseError& e, const CLI::App& app, const CLI::App* where,
                      const std::vector<std::string>& args);

// " (see `lucent SUB --help`)", or `lucent --help` where sub is empty.
std::string seeHelp(const std::string& sub);

}  // namespace lucent::tools
