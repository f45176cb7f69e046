// Private helpers of the hw file readers and writers (see io_util.h).
#include "io_util.h"

#include <cmath>
#include <sstream>
#include <system_error>

namespace thermo::hw::internal {

void AppendNumber(std::string* out, double v) {
  char buf[64];
  auto result = std::to_chars(buf, buf + sizeof(buf), v);
  out->append(buf, result.ptr);
}

void AppendNumber(std::string* out, float v) {
  char buf[64];
  auto result = std::to_chars(buf, buf + sizeof(buf), v);
  out->append(buf, result.ptr);
}

void AppendInt(std::string* out, long long v) {
  char buf[32];
  auto result = std::to_chars(buf, buf + sizeof(buf), v);
  out->append(buf, result.ptr);
}

namespace {
template <typename T>
bool ParseFloating(std::string_view text, T* v, bool allow_nonfinite) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return false;
  auto result = std::from_chars(text.data(), text.data() + text.size(), *v);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size()) return false;
  return allow_nonfinite || std::isfinite(*v);
}
}  // namespace

bool ParseDouble(std::string_view text, double* v, bool allow_nonfinite) {
  return ParseFloating(text, v, allow_nonfinite);
}

bool ParseFloat(std::string_view text, float* v, bool allow_nonfinite) {
  return ParseFloating(text, v, allow_nonfinite);
}

bool ParseInt(std::string_view text, long long* v) {
  if (text.empty()) return false;
  auto result = std::from_chars(text.data(), text.data() + text.size(), *v);
  return result.ec == std::errc() && result.ptr == text.data() + text.size();
}

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

namespace {
constexpr std::size_t kBufferBytes = 1 << 20;
}

BufferedWriter::BufferedWriter(const std::filesystem::path& file)
    : file_(file), out_(file, std::ios::binary | std::ios::trunc) {
  ok_ = static_cast<bool>(out_);
  buffer_.reserve(kBufferBytes + 4096);
}

void BufferedWriter::Drain() {
  if (ok_ && !buffer_.empty()) {
    out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    ok_ = static_cast<bool>(out_);
  }
  buffer_.clear();
}

void BufferedWriter::FlushLine() {
  buffer_ += line_;
  line_.clear();
  if (buffer_.size() >= kBufferBytes) Drain();
}

void BufferedWriter::Write(const void* data, std::size_t bytes) {
  buffer_.append(static_cast<const char*>(data), bytes);
  if (buffer_.size() >= kBufferBytes) Drain();
}

bool BufferedWriter::Close(std::string* error) {
  FlushLine();
  Drain();
  if (ok_) {
    out_.close();
    ok_ = static_cast<bool>(out_);
  }
  if (!ok_ && error) *error = FileError(file_, "cannot write (disk full or no permission?)");
  return ok_;
}

std::string FileError(const std::filesystem::path& file, const std::string& what) {
  return file.string() + ": " + what;
}

bool OpenForBinaryReading(const std::filesystem::path& file, std::ifstream* in,
                          std::string* error) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    *error = FileError(file, "missing file");
    return false;
  }
  in->open(file, std::ios::binary);
  if (!*in) {
    *error = FileError(file, "cannot open for reading");
    return false;
  }
  return true;
}

std::string PlyHeader(std::size_t vertex_count,
                      const std::vector<std::pair<std::string, std::string>>& properties,
                      const std::string& comment, const std::vector<std::string>& extra_comments) {
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\n";
  if (!comment.empty()) header << "comment " << comment << "\n";
  for (const std::string& extra : extra_comments) header << "comment " << extra << "\n";
  header << "element vertex " << vertex_count << "\n";
  for (const auto& [type, name] : properties) header << "property " << type << " " << name << "\n";
  header << "end_header\n";
  return header.str();
}

bool BufferedWriter::Opened(std::string* error) const {
  if (!ok_) *error = FileError(file_, "cannot open for writing");
  return ok_;
}

bool ReadPlyRecords(const std::filesystem::path& file, const PlyLayout& layout,
                    std::vector<char>* records, std::string* error) {
  std::ifstream in(file, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(layout.data_offset));
  records->resize(layout.record_bytes * layout.vertex_count);
  in.read(records->data(), static_cast<std::streamsize>(records->size()));
  if (!in) {
    *error = FileError(file, "truncated PLY (read failed)");
    return false;
  }
  return true;
}

namespace {
std::size_t PlyTypeBytes(const std::string& type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" ||
      type == "float32")
    return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

// The header lines of a PLY read so far.
struct PlyHeaderState {
  bool have_format = false, have_vertex = false;
  std::vector<std::pair<std::string, std::string>> found;  // vertex properties, in order
  std::size_t record_bytes = 0;
};

// Takes one header line (fields: its words, not empty, not end_header): a
// comment into layout->comments, the format, the one vertex element's count
// into layout->vertex_count, a vertex property; false with *error otherwise.
bool ReadPlyHeaderLine(const std::filesystem::path& file, const std::string& line,
                       const std::vector<std::string_view>& fields, PlyHeaderState* state,
                       PlyLayout* layout, std::string* error) {
  if (fields[0] == "comment") {
    layout->comments.push_back(line.size() > 8 ? line.substr(8) : std::string());
    return true;
  }
  if (fields[0] == "obj_info") return true;
  if (fields[0] == "format") {
    if (fields.size() != 3 || fields[1] != "binary_little_endian") {
      *error = FileError(file, "PLY format must be binary_little_endian 1.0, got '" + line + "'");
      return false;
    }
    state->have_format = true;
  } else if (fields[0] == "element") {
    long long count = 0;
    if (state->have_vertex || fields.size() != 3 || fields[1] != "vertex" ||
        !ParseInt(fields[2], &count) || count < 0) {
      *error = FileError(file, "expected exactly one 'element vertex N', got '" + line + "'");
      return false;
    }
    layout->vertex_count = static_cast<std::size_t>(count);
    state->have_vertex = true;
  } else if (fields[0] == "property") {
    if (!state->have_vertex || fields.size() != 3 || PlyTypeBytes(std::string(fields[1])) == 0) {
      *error = FileError(file, "unsupported PLY property line '" + line + "'");
      return false;
    }
    state->found.emplace_back(std::string(fields[1]), std::string(fields[2]));
    state->record_bytes += PlyTypeBytes(std::string(fields[1]));
  } else {
    *error = FileError(file, "unexpected PLY header line '" + line + "'");
    return false;
  }
  return true;
}

// Checks that the file holds exactly layout's vertex records after the
// header: the announced count against the file size before anything is
// allocated for it, and without forming count × record size (which can wrap).
bool CheckPlyDataSize(const std::filesystem::path& file, const PlyLayout& layout,
                      std::string* error) {
  const std::size_t offset = layout.data_offset, record_bytes = layout.record_bytes;
  std::error_code ec;
  const auto file_bytes = std::filesystem::file_size(file, ec);
  const std::size_t size = ec ? 0 : static_cast<std::size_t>(file_bytes);
  const std::size_t data_bytes = size > offset ? size - offset : 0;
  if (ec || record_bytes == 0 || layout.vertex_count > data_bytes / record_bytes) {
    *error = FileError(
        file, "truncated PLY: header announces " + std::to_string(layout.vertex_count) +
                  " vertices of " + std::to_string(record_bytes) + " bytes but the file has " +
                  std::to_string(size) + " bytes, " + std::to_string(data_bytes) +
                  " after the header (room for " +
                  std::to_string(record_bytes ? data_bytes / record_bytes : 0) + " vertices)");
    return false;
  }
  const std::size_t needed = offset + layout.vertex_count * record_bytes;
  if (size > needed) {
    *error = FileError(
        file, "PLY has " + std::to_string(size - needed) + " bytes after the announced vertices");
    return false;
  }
  return true;
}

}  // namespace

bool ReadPlyHeader(const std::filesystem::path& file,
                   const std::vector<std::pair<std::string, std::string>>& properties,
                   PlyLayout* layout, std::string* error) {
  std::ifstream in;
  if (!OpenForBinaryReading(file, &in, error)) return false;
  std::string line;
  std::size_t offset = 0;
  int line_number = 0;
  auto next_line = [&]() -> bool {
    if (!std::getline(in, line)) return false;
    offset += line.size() + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  };
  if (!next_line() || line != "ply") {
    *error = FileError(file, "not a PLY file (first line must be 'ply')");
    return false;
  }
  PlyHeaderState state;
  while (true) {
    if (!next_line()) {
      *error = FileError(file, "truncated PLY header (no 'end_header')");
      return false;
    }
    if (line_number > 200) {
      *error = FileError(file, "PLY header longer than 200 lines");
      return false;
    }
    auto fields = SplitFields(line);
    if (fields.empty()) continue;
    if (fields[0] == "end_header") break;
    if (!ReadPlyHeaderLine(file, line, fields, &state, layout, error)) return false;
  }
  if (!state.have_format || !state.have_vertex) {
    *error = FileError(file, "PLY header lacks 'format' or 'element vertex'");
    return false;
  }
  if (state.found != properties) {
    std::string expected;
    for (const auto& [type, name] : properties) expected += " " + type + " " + name + ";";
    *error = FileError(file, "PLY vertex properties differ from the expected:" + expected);
    return false;
  }
  layout->data_offset = offset;
  layout->record_bytes = state.record_bytes;
  return CheckPlyDataSize(file, *layout, error);
}

}  // namespace thermo::hw::internal
