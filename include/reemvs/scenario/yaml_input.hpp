#pragma once
// The one way reemvs reads a YAML input file (a scenario, a campaign): the
// same checks before any YAML is parsed, the same errors (file, line; exit 2).
//   - a regular file (a FIFO, a device or a directory is refused, never read),
//     at most kMaxInputFileBytes;
//   - valid UTF-8 throughout;
//   - line breaks as YAML 1.2 has them: CR LF, LF and a lone CR each end a
//     line (yaml-cpp 0.7 would take a lone CR as part of the line, so that
//     "# comment\rkey: 1" hid the key inside the comment);
//   - one document: a "---" after content, or a "..." anywhere, is refused
//     (yaml-cpp would silently ignore the documents after the first).
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace reemvs {

// Largest input file read (bytes): the reference scenario is 6 kB and the
// largest shipped campaign 2 kB.
inline constexpr std::uintmax_t kMaxInputFileBytes = 1 << 20;

// Longest scenario or campaign name: one path component that every file
// system takes, with room for a campaign's "_<id>".
inline constexpr size_t kMaxNameLength = 100;
// A name is one safe path component: letters, digits, '_', '-', '.', not "." or "..".
bool safeName(const std::string& s);
bool validUtf8(const std::string& s);

// For "unknown key 'lamda' (did you mean 'lambda'?)": the name of `known`
// nearest to `name` by edit distance, if it is within a third of the name's
// length (at least 1, at most kMaxSuggestionDistance edits); empty otherwise.
inline constexpr size_t kMaxSuggestionDistance = 3;
std::string nearestName(const std::string& name, const std::vector<std::string>& known);

// CR LF and lone CR turned into LF (YAML 1.2's line breaks: the line numbers
// of errors then count lines as an editor does).
std::string normaliseLineBreaks(std::string text);

// The file's text, checked and with its line breaks normalised; `what` names
// the kind of file in errors ("scenario", "campaign").  Throws InputError.
std::string readInputFile(const std::filesystem::path& file, const std::string& what);

// The text (normalised) as one YAML document: InputError with the line for a
// second document, a syntax error, or content the parser stopped before.
// Returns a null node for a file of comments only.
YAML::Node parseOneDocument(const std::string& text, const std::string& fname);

}  // namespace reemvs
