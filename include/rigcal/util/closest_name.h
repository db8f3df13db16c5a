// "Did you mean ...?" for a name the user mistyped: the closest of the names
// a program accepts (flags, subcommands, YAML keys), by edit distance.
#pragma once

#include <string>
#include <vector>

namespace rigcal {

// Levenshtein distance (insertions, deletions, substitutions; transposing two
// adjacent characters counts 1), case-sensitive.
int EditDistance(const std::string& a, const std::string& b);

// The candidate closest to `name` when it is close enough to be a typo: at most
// max(1, |name| / 3) edits, or `name` is a prefix of it (--thread -> --threads).
// Ties go to the candidate listed first. Empty when none qualifies or `name`
// is itself a candidate.
std::string ClosestName(const std::string& name, const std::vector<std::string>& candidates);

// "; did you mean 'x'?" for ClosestName's answer, or "" when it has none.
std::string DidYouMean(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace rigcal
