// Strict YAML value readers with file positions, number formatting and the
// did-you-mean helper used by every file format of scenarios/.
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <string_view>

#include "scenario_internal.h"

namespace thermo::scenarios::internal {

std::string FormatDouble(double value) {
  if (!std::isfinite(value)) return std::isnan(value) ? ".nan" : (value > 0 ? ".inf" : "-.inf");
  if (value == 0.0) return std::signbit(value) ? "-0" : "0";
  char buffer[64];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", precision, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  return buffer;
}

namespace {

int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const int above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string Join(const std::vector<std::string>& words) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) out += (i ? ", " : "") + words[i];
  return out;
}

SourcePosition PositionOf(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null() || mark.line < 0) return {};
  return {mark.line + 1, mark.column + 1};
}

// A plain decimal number: digits, sign, point, exponent; nothing else (no
// .nan, .inf, hex or words), and it must fit in a double.
bool ParseDecimal(const std::string& text, double* out) {
  if (text.empty() || text.size() > 64) return false;
  for (char c : text) {
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '.' ||
          c == 'e' || c == 'E'))
      return false;
  }
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(value)) return false;
  *out = value;
  return true;
}

}  // namespace

std::string ClosestWord(const std::string& word, const std::vector<std::string>& allowed) {
  std::string best;
  int best_distance = 1 << 30;
  for (const std::string& candidate : allowed) {
    const int distance = EditDistance(word, candidate);
    if (distance < best_distance) {
      best_distance = distance;
      best = candidate;
    }
  }
  const int limit = std::max(2, static_cast<int>(word.size()) / 3);
  return best_distance <= limit ? best : std::string();
}

std::string MarkTable::Prefix(const std::string& path) const {
  std::string p = path;
  while (true) {
    auto it = positions.find(p);
    if (it != positions.end() && it->second.line > 0) {
      return filename + ":" + std::to_string(it->second.line) + ":" +
             std::to_string(it->second.column) + ": ";
    }
    const std::size_t cut = p.find_last_of(".[");
    if (cut == std::string::npos || p.empty()) break;
    p = p.substr(0, cut);
    if (p.empty()) break;
  }
  auto root = positions.find("");
  if (root != positions.end() && root->second.line > 0) {
    return filename + ":" + std::to_string(root->second.line) + ":" +
           std::to_string(root->second.column) + ": ";
  }
  return filename + ": ";
}

std::string Describe(const YAML::Node& node) {
  std::string text;
  try {
    if (!node.IsDefined()) {
      text = "nothing";
    } else if (node.IsNull()) {
      text = "an empty value";
    } else if (node.IsScalar()) {
      text = (node.Tag() == "!" ? "\"" + node.Scalar() + "\"" : node.Scalar());
    } else {
      YAML::Emitter emitter;
      emitter << YAML::Flow << node;
      text = emitter.c_str();
    }
  } catch (const std::exception&) {
    text = "an unprintable value";
  }
  for (char& c : text) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

void Reader::Record(const YAML::Node& node, const std::string& key) {
  if (marks_ == nullptr) return;
  const SourcePosition position = PositionOf(node);
  if (position.line > 0) marks_->positions[key] = position;
}

bool Reader::Fail(const YAML::Node& node, const std::string& key, const std::string& message) {
  Record(node, key);
  const std::string prefix = marks_ ? marks_->Prefix(key) : std::string();
  error_ = prefix + "key '" + key + "': " + message;
  return false;
}

bool Reader::FailAt(const std::string& key, const std::string& message) {
  const std::string prefix = marks_ ? marks_->Prefix(key) : std::string();
  error_ = prefix + "key '" + key + "': " + message;
  return false;
}

bool Reader::Keys(const YAML::Node& node, const std::string& path,
                  const std::vector<std::string>& allowed) {
  Record(node, path);
  if (!node.IsMap()) {
    return Fail(node, path.empty() ? "(top level)" : path,
                "must be a mapping of " + Join(allowed) + " (got " + Describe(node) + ")");
  }
  std::set<std::string> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key_path_base = path.empty() ? "" : path + ".";
    if (!it->first.IsScalar()) {
      return Fail(it->first, path.empty() ? "(top level)" : path,
                  "keys must be plain words (got " + Describe(it->first) + ")");
    }
    const std::string name = it->first.Scalar();
    const std::string key_path = key_path_base + name;
    Record(it->first, key_path);
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      const std::string closest = ClosestWord(name, allowed);
      return Fail(it->first, key_path,
                  "unknown key" + (closest.empty() ? "" : "; did you mean '" + closest + "'?") +
                      " (allowed: " + Join(allowed) + ")");
    }
    if (!seen.insert(name).second) return Fail(it->first, key_path, "appears twice");
    Record(it->second, key_path);
  }
  return true;
}

bool Reader::Require(const YAML::Node& map, const std::string& path, const std::string& name) {
  if (map[name]) return true;
  const std::string key = path.empty() ? name : path + "." + name;
  return Fail(map, key, "missing required key");
}

bool Reader::Number(const YAML::Node& node, const std::string& key, double* out) {
  Record(node, key);
  if (!node.IsScalar()) return Fail(node, key, "must be a number (got " + Describe(node) + ")");
  if (node.Tag() == "!") {
    return Fail(node, key, "must be a number, not a quoted string (got " + Describe(node) + ")");
  }
  if (!ParseDecimal(node.Scalar(), out)) {
    return Fail(node, key, "must be a finite decimal number (got " + Describe(node) + ")");
  }
  return true;
}

bool Reader::Unsigned(const YAML::Node& node, const std::string& key, std::uint64_t* out) {
  Record(node, key);
  const std::string what = "must be a whole number in [0, 18446744073709551615]";
  if (!node.IsScalar() || node.Tag() == "!")
    return Fail(node, key, what + " (got " + Describe(node) + ")");
  const std::string& text = node.Scalar();
  if (text.empty() || text.size() > 20 ||
      !std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return Fail(node, key, what + " (got " + Describe(node) + ")");
  }
  errno = 0;
  const unsigned long long value = std::strtoull(text.c_str(), nullptr, 10);
  if (errno == ERANGE) return Fail(node, key, what + " (got " + Describe(node) + ")");
  *out = static_cast<std::uint64_t>(value);
  return true;
}

bool Reader::Int(const YAML::Node& node, const std::string& key, int* out) {
  Record(node, key);
  const std::string what = "must be a whole number";
  if (!node.IsScalar() || node.Tag() == "!")
    return Fail(node, key, what + " (got " + Describe(node) + ")");
  const std::string& text = node.Scalar();
  std::size_t start = (!text.empty() && (text[0] == '-' || text[0] == '+')) ? 1 : 0;
  if (text.size() == start || text.size() > 10 ||
      !std::all_of(text.begin() + static_cast<std::ptrdiff_t>(start), text.end(),
                   [](char c) { return c >= '0' && c <= '9'; })) {
    return Fail(node, key, what + " (got " + Describe(node) + ")");
  }
  const long long value = std::strtoll(text.c_str(), nullptr, 10);
  if (value > 1000000000LL || value < -1000000000LL) {
    return Fail(node, key, what + " of at most 1e9 in size (got " + Describe(node) + ")");
  }
  *out = static_cast<int>(value);
  return true;
}

bool Reader::Bool(const YAML::Node& node, const std::string& key, bool* out) {
  Record(node, key);
  if (node.IsScalar() && node.Tag() != "!") {
    if (node.Scalar() == "true") {
      *out = true;
      return true;
    }
    if (node.Scalar() == "false") {
      *out = false;
      return true;
    }
  }
  return Fail(node, key, "must be true or false (got " + Describe(node) + ")");
}

bool Reader::String(const YAML::Node& node, const std::string& key, std::string* out) {
  Record(node, key);
  if (!node.IsScalar() || node.Scalar().empty()) {
    return Fail(node, key, "must be a non-empty text (got " + Describe(node) + ")");
  }
  *out = node.Scalar();
  return true;
}

bool Reader::Numbers(const YAML::Node& node, const std::string& key, int n, const std::string& what,
                     double* out) {
  Record(node, key);
  if (!node.IsSequence() || static_cast<int>(node.size()) != n) {
    return Fail(node, key, "must be " + what + " (got " + Describe(node) + ")");
  }
  for (int i = 0; i < n; ++i) {
    const YAML::Node item = node[static_cast<std::size_t>(i)];
    double value = 0.0;
    if (!item.IsScalar() || item.Tag() == "!" || !ParseDecimal(item.Scalar(), &value)) {
      return Fail(item, key,
                  "must be " + what + "; element " + std::to_string(i + 1) +
                      " is not a finite number (got " + Describe(node) + ")");
    }
    out[i] = value;
  }
  return true;
}

bool Reader::Choice(const YAML::Node& node, const std::string& key,
                    const std::vector<std::string>& allowed, int* index) {
  Record(node, key);
  if (node.IsScalar()) {
    const auto it = std::find(allowed.begin(), allowed.end(), node.Scalar());
    if (it != allowed.end()) {
      *index = static_cast<int>(it - allowed.begin());
      return true;
    }
    const std::string closest = ClosestWord(node.Scalar(), allowed);
    return Fail(node, key,
                "must be one of " + Join(allowed) + " (got " + Describe(node) + ")" +
                    (closest.empty() ? "" : "; did you mean '" + closest + "'?"));
  }
  return Fail(node, key, "must be one of " + Join(allowed) + " (got " + Describe(node) + ")");
}

bool ReadYamlFile(const std::filesystem::path& file, const std::string& kind, std::string* text,
                  std::string* error) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) {
    *error = file.string() + ": is a directory; give the " + kind + " file (.yaml)";
    return false;
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    *error = file.string() + ": cannot open the " + kind + " file";
    return false;
  }
  std::string out;
  char chunk[1 << 16];
  while (in && out.size() <= kMaxYamlBytes) {
    in.read(chunk, sizeof(chunk));
    out.append(chunk, static_cast<std::size_t>(in.gcount()));
  }
  if (out.size() > kMaxYamlBytes) {
    *error = file.string() + ": more than 4 MiB (reading stops there); a " + kind +
             " file is a few kilobytes";
    return false;
  }
  if (in.bad()) {
    *error = file.string() + ": cannot read the " + kind + " file";
    return false;
  }
  *text = std::move(out);
  return true;
}

namespace {

// The 1-based line of the '---' that starts the document at `mark` (the
// last separator line at or before it, or the last separator when the mark
// is null); 0 when there is no such line (yaml-cpp reads some malformed text,
// such as ", ", as one empty document after another without a '---').
int SeparatorLine(const std::string& text, const YAML::Mark& mark) {
  std::vector<int> separators;
  int line = 1;
  for (std::size_t start = 0; start < text.size(); ++line) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string_view l(text.data() + start, end - start);
    if (l.substr(0, 3) == "---" && (l.size() == 3 || l[3] == ' ' || l[3] == '\t' || l[3] == '\r'))
      separators.push_back(line);
    start = end + 1;
  }
  if (separators.empty()) return 0;
  if (mark.is_null() || mark.line < 0) return separators.back();
  int best = 0;
  for (int s : separators)
    if (s <= mark.line + 1) best = s;
  return best;
}

// Parser events that only count documents and keep the start of the second.
struct DocumentCounter : YAML::EventHandler {
  int documents = 0;
  YAML::Mark second_start = YAML::Mark::null_mark();
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents == 2) second_start = mark;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

}  // namespace

bool LoadYaml(const std::string& text, const std::string& filename, YAML::Node* root,
              std::string* error) {
  if (text.size() > kMaxYamlBytes) {
    *error = filename + ": file is larger than 4 MiB; a scenario file is a few kilobytes";
    return false;
  }
  int line = 1, column = 1;
  for (unsigned char c : text) {
    if (c == 0 || (c < 0x20 && c != '\n' && c != '\r' && c != '\t') || c == 0x7f) {
      *error = filename + ":" + std::to_string(line) + ":" + std::to_string(column) +
               ": not a YAML text file (control byte " + std::to_string(c) + ")";
      return false;
    }
    if (c == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  try {
    // Counts the documents, stopping at the second: yaml-cpp's LoadAll never
    // ends on some text (", " yields one empty document after another until
    // memory runs out), so it is not used.
    DocumentCounter counter;
    std::istringstream stream(text);
    YAML::Parser parser(stream);
    while (counter.documents < 2 && parser.HandleNextDocument(counter)) {
    }
    if (counter.documents > 1) {
      const int separator = SeparatorLine(text, counter.second_start);
      if (separator > 0) {
        *error = filename + ":" + std::to_string(separator) +
                 ":1: a second YAML document starts here ('---'); the file must hold one "
                 "document (remove this line and the text after it, or the '---')";
      } else {
        const YAML::Mark& m = counter.second_start;
        const bool known = !m.is_null() && m.line >= 0;
        *error = filename + ":" + std::to_string(known ? m.line + 1 : 1) + ":" +
                 std::to_string(known ? m.column + 1 : 1) +
                 ": YAML syntax error: the text does not read as one mapping (the parser starts "
                 "another document here, with no '---'); check the brackets, quotes and commas "
                 "up to this point";
      }
      return false;
    }
    *root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    const int l = e.mark.is_null() ? 1 : e.mark.line + 1;
    const int col = e.mark.is_null() ? 1 : e.mark.column + 1;
    *error = filename + ":" + std::to_string(l) + ":" + std::to_string(col) +
             ": YAML syntax error: " + e.msg;
    return false;
  } catch (const std::exception& e) {
    *error = filename + ": cannot parse YAML: " + e.what();
    return false;
  }
  return true;
}

bool LoadYamlFile(const std::filesystem::path& file, const std::string& kind,
                  const std::string& schema, YAML::Node* root, std::string* error) {
  std::string text;
  if (!ReadYamlFile(file, kind, &text, error)) return false;
  const std::string filename = file.string();
  if (!LoadYaml(text, filename, root, error)) return false;
  if (!root->IsDefined() || root->IsNull()) {
    *error = filename + ":1:1: empty file; a " + kind + " starts with 'schema: " + schema + "'";
    return false;
  }
  return true;
}

}  // namespace thermo::scenarios::internal
