#include "reemvs/scenario/yaml_input.hpp"

#include <algorithm>
#include <sstream>

#include "reemvs/core/errors.hpp"
#include "reemvs/core/file_read.hpp"

namespace reemvs {

namespace {
// Where the first byte that does not start a valid UTF-8 sequence is, or npos.
size_t firstInvalidUtf8(const std::string& s) {
  for (size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    const int n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    if (n == 0 || i + n > s.size()) return i;
    for (int k = 1; k < n; ++k)
      if ((static_cast<unsigned char>(s[i + k]) >> 6) != 0x2) return i;
    i += static_cast<size_t>(n);
  }
  return std::string::npos;
}
}  // namespace

bool validUtf8(const std::string& s) { return firstInvalidUtf8(s) == std::string::npos; }

bool safeName(const std::string& s) {
  if (s.empty() || s.size() > kMaxNameLength || s == "." || s == "..") return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
  });
}

std::string normaliseLineBreaks(std::string text) {
  if (text.find('\r') == std::string::npos) return text;
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '\r') {
      out += text[i];
    } else {
      out += '\n';
      if (i + 1 < text.size() && text[i + 1] == '\n') ++i;  // CR LF is one break
    }
  }
  return out;
}

std::string readInputFile(const std::filesystem::path& file, const std::string& what) {
  FileRead r = readRegularFile(file, kMaxInputFileBytes);
  switch (r.status) {
    case FileRead::Status::Ok: break;
    case FileRead::Status::Missing: throw InputError(file.string(), "", 0, "no such " + what + " file");
    case FileRead::Status::NotRegular: throw InputError(file.string(), "", 0, r.error + ": not a " + what + " file");
    case FileRead::Status::TooLarge: throw InputError(file.string(), "", 0, r.error + ": not a " + what + " file");
    case FileRead::Status::Unreadable: throw InputError(file.string(), "", 0, "cannot read " + what + " file: " + r.error);
  }
  std::string text = std::move(r.text);
  if (const size_t bad = firstInvalidUtf8(text); bad != std::string::npos) {
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(bad), '\n'));
    throw InputError(file.string(), "", line, "not valid UTF-8");
  }
  return normaliseLineBreaks(std::move(text));
}

YAML::Node parseOneDocument(const std::string& text, const std::string& fname) {
  // Decided on the text: yaml-cpp 0.7's LoadAll does not return on some
  // malformed input (",\n...").
  int first_content_line = 0;
  {
    std::istringstream lines(text);
    bool content = false;
    int n = 0;
    for (std::string l; std::getline(lines, l);) {
      ++n;
      const auto starts = [&l](const char* m) { return l.rfind(m, 0) == 0 && (l.size() == 3 || l[3] == ' ' || l[3] == '\t'); };
      const bool marker3 = starts("---"), marker_end = starts("...");
      if (marker_end || (marker3 && content))
        throw InputError(fname, "", n, "a second YAML document (or a document end): the file is one mapping");
      const size_t first = l.find_first_not_of(" \t");
      if (!marker3 && first != std::string::npos && l[first] != '#') {
        if (!content) first_content_line = n;
        content = true;
      }
    }
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(fname, "", e.mark.line + 1, std::string("YAML syntax error: ") + e.msg);
  }
  // yaml-cpp reads some malformed text (a first line ",") as an empty document
  // and ignores the rest: content that gave no node is an error, not defaults.
  if ((!root || root.IsNull()) && first_content_line > 0)
    throw InputError(fname, "", first_content_line, "not a YAML mapping (the reader stopped here)");
  return root;
}

std::string nearestName(const std::string& name, const std::vector<std::string>& known) {
  // Levenshtein distance, one row at a time.
  const auto distance = [](const std::string& a, const std::string& b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
      size_t diag = row[0];
      row[0] = i;
      for (size_t j = 1; j <= b.size(); ++j) {
        const size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
        diag = up;
      }
    }
    return row[b.size()];
  };
  const size_t limit = std::min(kMaxSuggestionDistance, std::max<size_t>(1, name.size() / 3));
  std::string best;
  size_t best_d = limit + 1;
  for (const std::string& k : known)
    if (const size_t d = distance(name, k); d < best_d) best_d = d, best = k;
  return best;
}

}  // namespace reemvs
