// Private helpers of the hw file readers and writers: shortest round-trip
// number formatting, strict number parsing, a buffered line writer, file stems
// and the generic binary little-endian PLY header reader.
#pragma once

#include <charconv>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace thermo::hw::internal {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "the PLY readers and writers assume a little-endian host");

// Appends the shortest decimal text that reads back to exactly v.
void AppendNumber(std::string* out, double v);
void AppendNumber(std::string* out, float v);
void AppendInt(std::string* out, long long v);

// Parses the whole of text as a number (no trailing characters). "nan" and
// "inf" are rejected unless allow_nonfinite.
bool ParseDouble(std::string_view text, double* v, bool allow_nonfinite = false);
bool ParseFloat(std::string_view text, float* v, bool allow_nonfinite = false);
bool ParseInt(std::string_view text, long long* v);

// Splits a line at spaces and tabs into non-empty fields.
std::vector<std::string_view> SplitFields(std::string_view line);

// Streams text to a file through a fixed-size buffer; Close() reports write
// errors. Never holds the whole file in memory.
class BufferedWriter {
 public:
  explicit BufferedWriter(const std::filesystem::path& file);
  bool ok() const { return ok_; }
  // ok(); otherwise false with *error "FILE: cannot open for writing".
  bool Opened(std::string* error) const;
  std::string& line() { return line_; }
  // Appends line() to the output and clears it.
  void FlushLine();
  void Write(const void* data, std::size_t bytes);
  bool Close(std::string* error);

 private:
  std::filesystem::path file_;
  std::ofstream out_;
  std::string line_;
  std::string buffer_;
  bool ok_ = false;
  void Drain();
};

// A binary little-endian PLY's vertex header, checked against the exact
// property list (type, name) expected; fails naming the file otherwise.
struct PlyLayout {
  std::size_t vertex_count = 0;
  std::size_t data_offset = 0;  // bytes from the start of the file
  std::size_t record_bytes = 0;
  std::vector<std::string> comments;  // text after "comment ", in header order
};
bool ReadPlyHeader(const std::filesystem::path& file,
                   const std::vector<std::pair<std::string, std::string>>& properties,
                   PlyLayout* layout, std::string* error);
// Reads the layout's vertex records (after ReadPlyHeader) into *records.
bool ReadPlyRecords(const std::filesystem::path& file, const PlyLayout& layout,
                    std::vector<char>* records, std::string* error);
// The PLY header text for the given vertex properties, with one comment line
// per extra_comments entry after the main comment.
std::string PlyHeader(std::size_t vertex_count,
                      const std::vector<std::pair<std::string, std::string>>& properties,
                      const std::string& comment,
                      const std::vector<std::string>& extra_comments = {});

template <typename T>
void AppendBinary(std::string* out, T v) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &v, sizeof(T));
  out->append(bytes, sizeof(T));
}

template <typename T>
T LoadBinary(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

// Error text "FILE: what".
std::string FileError(const std::filesystem::path& file, const std::string& what);

// Opens `file` (a regular file) for binary reading into *in; false with
// *error "FILE: missing file" or "FILE: cannot open for reading".
bool OpenForBinaryReading(const std::filesystem::path& file, std::ifstream* in, std::string* error);

}  // namespace thermo::hw::internal
