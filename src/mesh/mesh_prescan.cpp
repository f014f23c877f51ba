#include "mesh_prescan.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/text.hpp"

namespace graspmap::detail {

namespace {

std::string count_text(std::uint64_t n) {
  return std::to_string(n);
}

/// Splits text into lines ('\n', a trailing '\r' dropped), from `begin`.
class LineReader {
 public:
  LineReader(std::string_view text, std::size_t begin) : text_(text), pos_(begin) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
    line = text_.substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = end + 1;
    ++number_;
    return true;
  }
  std::size_t position() const { return pos_; }
  std::size_t number() const { return number_; }

 private:
  std::string_view text_;
  std::size_t pos_;
  std::size_t number_ = 0;
};

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (true) {
    i = line.find_first_not_of(" \t\r\f\v", i);
    if (i == std::string_view::npos) return out;
    const std::size_t end = std::min(line.find_first_of(" \t\r\f\v", i), line.size());
    out.push_back(line.substr(i, end - i));
    i = end;
  }
}

/// The first control character of a line (a byte below 0x20 other than a tab), or -1. Assimp's
/// text readers disagree with `words` about form feeds, vertical tabs and lone carriage returns
/// (some end a line there, some read them inside a number), so text lines hold none of them.
int control_character(std::string_view line) {
  for (const char c : line)
    if (static_cast<unsigned char>(c) < 0x20 && c != '\t') return static_cast<unsigned char>(c);
  return -1;
}

/// A whole number token (a sign allowed), or false.
bool whole_number(std::string_view word, long long& value) {
  if (!word.empty() && word.front() == '+') word.remove_prefix(1);
  const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
  return error == std::errc() && end == word.data() + word.size();
}

/// A decimal number token as strtod reads it (nan and inf included: they are refused later, with
/// the coordinate checks of every format).
bool real_number(std::string_view word) {
  const std::string text(word);
  char* end = nullptr;
  std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size();
}

/// The longest number token read: Assimp's parsers copy a token into a fixed buffer and read the
/// rest of a longer one as further numbers, and its fast_atof overflows past 19 integer digits.
constexpr std::size_t kMaxNumberLength = 64;
constexpr std::size_t kMaxIntegerDigits = 15;

/// Significant digits before the decimal point or exponent ("007.5e3": 1).
std::size_t integer_digits(std::string_view word) {
  std::size_t i = 0;
  if (i < word.size() && (word[i] == '+' || word[i] == '-')) ++i;
  while (i < word.size() && word[i] == '0') ++i;
  std::size_t digits = 0;
  while (i < word.size() && word[i] >= '0' && word[i] <= '9') ++i, ++digits;
  return digits;
}

// ---- PLY ----

struct PlyProperty {
  std::string name;
  bool list = false;
  std::size_t size = 0;        ///< scalar: its bytes; list: the bytes of one item
  std::size_t count_size = 0;  ///< list: the bytes of its length
  bool count_signed = false;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  bool has_list() const {
    for (const PlyProperty& p : properties)
      if (p.list) return true;
    return false;
  }
  std::size_t fixed_bytes() const {
    std::size_t bytes = 0;
    for (const PlyProperty& p : properties) bytes += p.list ? p.count_size : p.size;
    return bytes;
  }
};

/// Bytes of one value of a PLY type, 0 for an unknown type; `is_signed` for the list lengths.
std::size_t ply_type_size(std::string_view type, bool* is_signed = nullptr) {
  struct Type {
    std::string_view name;
    std::size_t size;
    bool is_signed;
  };
  static constexpr Type kTypes[] = {
      {"char", 1, true},  {"uchar", 1, false},  {"int8", 1, true},   {"uint8", 1, false},
      {"short", 2, true}, {"ushort", 2, false}, {"int16", 2, true},  {"uint16", 2, false},
      {"int", 4, true},   {"uint", 4, false},   {"int32", 4, true},  {"uint32", 4, false},
      {"float", 4, true}, {"float32", 4, true}, {"double", 8, true}, {"float64", 8, true}};
  for (const Type& t : kTypes)
    if (t.name == type) {
      if (is_signed) *is_signed = t.is_signed;
      return t.size;
    }
  return 0;
}

class PlyCheck {
 public:
  PlyCheck(const std::string& path, std::string_view bytes) : path_(path), bytes_(bytes) {}

  void run() {
    read_header();
    check_declared_sizes();
    if (format_ == Format::ascii)
      walk_ascii();
    else
      walk_binary();
  }

 private:
  enum class Format { ascii, little_endian, big_endian };

  [[noreturn]] void fail(const std::string& problem) const { throw FileError(path_, problem); }

  void read_header() {
    LineReader lines(bytes_, 0);
    std::string_view line;
    if (!lines.next(line) || words(line) != std::vector<std::string_view>{"ply"})
      fail("not a PLY file (the first line is not 'ply')");
    bool format_seen = false;
    while (lines.next(line)) {
      // Assimp's PLY reader looped forever seeking when a vertical tab followed end_header: the
      // header is text of printable characters and tabs.
      if (const int c = control_character(line); c >= 0)
        fail("the PLY header (line " + std::to_string(lines.number()) +
             ") holds a control character (byte " + std::to_string(c) + ")");
      const auto w = words(line);
      if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
      if (w[0] == "end_header") {
        if (w.size() != 1)
          fail("the PLY end_header line (line " + std::to_string(lines.number()) +
               ") holds more than 'end_header': " + printable(line));
        body_ = lines.position();
        header_lines_ = lines.number();
        if (!format_seen) fail("the PLY header has no format line");
        return;
      }
      if (w[0] == "format") {
        // Exactly "format TYPE 1.0", once, before the elements: Assimp leaked on a second format
        // line with a property glued to its version.
        if (w.size() != 3 || w[2] != "1.0")
          fail(
              "malformed PLY format line (want 'format ascii|binary_little_endian|"
              "binary_big_endian 1.0'): " +
              printable(line));
        if (format_seen || !elements_.empty())
          fail("a second PLY format line, or one after an element: " + printable(line));
        if (w[1] == "ascii")
          format_ = Format::ascii;
        else if (w[1] == "binary_little_endian")
          format_ = Format::little_endian;
        else if (w[1] == "binary_big_endian")
          format_ = Format::big_endian;
        else
          fail("unknown PLY format '" + printable(w[1]) + "'");
        format_seen = true;
      } else if (w[0] == "element") {
        long long count = 0;
        if (w.size() != 3 || !whole_number(w[2], count) || count < 0)
          fail("malformed PLY element line: " + printable(line));
        // Assimp reads the count of an element it does not know from the start of its name
        // ('444444444444444face 1': 1.2 billion instances, a 29 GB allocation; found by fuzzing).
        if (!std::isalpha(static_cast<unsigned char>(w[1][0])) && w[1][0] != '_')
          fail("a PLY element name must start with a letter: '" + printable(w[1]) + "' (line " +
               std::to_string(lines.number()) + ")");
        // Assimp 5.2 keeps one triangle of each strip (a 6-vertex strip of 4 triangles loads as
        // 1): a silently wrong mesh, so strips are refused.
        if (w[1] == "tristrips")
          fail("PLY triangle strips ('tristrips' element, line " + std::to_string(lines.number()) +
               ") are not supported: the mesh importer (Assimp 5.2) keeps one triangle of each "
               "strip; save the mesh with a 'face' element");
        // One vertex list and one face list: Assimp sizes the mesh's vertices by the first
        // 'vertex' element and its faces by the first 'face' element, and wrote a second,
        // longer one past the end of those arrays (a heap overflow, found by fuzzing).
        const bool again = std::any_of(elements_.begin(), elements_.end(),
                                       [&](const PlyElement& e) { return e.name == w[1]; });
        if (again && w[1] == "vertex")
          fail("a second PLY 'vertex' element (line " + std::to_string(lines.number()) +
               "): a mesh file holds one list of vertices");
        if (again && w[1] == "face")
          fail("a second PLY element of faces ('face', line " + std::to_string(lines.number()) +
               "; 'face' and 'tristrips' both list faces): a mesh file holds one");
        elements_.push_back({std::string(w[1]), static_cast<std::uint64_t>(count), {}});
      } else if (w[0] == "property") {
        if (elements_.empty()) fail("a PLY property before any element: " + printable(line));
        PlyProperty property;
        const bool list = w.size() >= 2 && w[1] == "list";
        if (w.size() != (list ? 5u : 3u)) fail("malformed PLY property line: " + printable(line));
        property.list = list;
        property.name = std::string(w.back());
        property.size = ply_type_size(w[list ? 3 : 1]);
        if (list) property.count_size = ply_type_size(w[2], &property.count_signed);
        if (property.size == 0 || (list && property.count_size == 0))
          fail("unknown PLY property type in: " + printable(line));
        if (list && (w[2] == "float" || w[2] == "float32" || w[2] == "double" || w[2] == "float64"))
          fail("a PLY list length must be an integer type: " + printable(line));
        elements_.back().properties.push_back(std::move(property));
      } else {
        fail("unknown PLY header line: " + printable(line));
      }
    }
    fail("the PLY header has no end_header line (truncated, or not a PLY file)");
  }

  // Every element takes at least one byte per property in binary (two in ASCII: digit and
  // separator): counts that cannot fit are refused before anything is walked or allocated.
  void check_declared_sizes() const {
    double needed = 0.0;
    for (const PlyElement& e : elements_) {
      double element_bytes = 0.0;
      for (const PlyProperty& p : e.properties)
        element_bytes +=
            format_ == Format::ascii ? 2.0 : static_cast<double>(p.list ? p.count_size : p.size);
      needed += static_cast<double>(e.count) * element_bytes;
      if (needed > static_cast<double>(bytes_.size()))
        fail("the header declares " + count_text(e.count) + " '" + printable(e.name) +
             "' elements, more than the file's " + count_text(bytes_.size()) +
             " bytes can hold (truncated or corrupt)");
    }
    for (const PlyElement& e : elements_) {
      if (e.name != "vertex") continue;
      int found = 0;
      for (const PlyProperty& p : e.properties)
        if (!p.list && (p.name == "x" || p.name == "y" || p.name == "z")) ++found;
      if (found < 3) fail("the PLY 'vertex' element has no x, y and z properties");
    }
    // Assimp reads a face's texture coordinates through its vertex index list, a null pointer
    // without one (SEGV in Release too).
    for (const PlyElement& e : elements_) {
      if (e.name != "face") continue;
      bool indices = false;
      bool texcoords = false;
      for (const PlyProperty& p : e.properties) {
        indices = indices || (p.list && vertex_index_list(p));
        texcoords = texcoords || (p.list && p.name == "texcoord");
      }
      if (texcoords && !indices)
        fail("the PLY 'face' element has a 'texcoord' list but no 'vertex_indices' list");
    }
  }

  /// A face's list of vertex indices, by the names Assimp reads.
  static bool vertex_index_list(const PlyProperty& p) {
    return p.name == "vertex_indices" || p.name == "vertex_index";
  }

  /// The lengths of a face's vertex index and texture coordinate lists (Assimp reads the last of
  /// each name).
  struct FaceLists {
    std::int64_t indices = 0;
    std::int64_t texcoords = 0;
    void note(const PlyProperty& p, std::int64_t length) {
      if (vertex_index_list(p))
        indices = length;
      else if (p.name == "texcoord")
        texcoords = length;
    }
  };

  // Assimp takes a face's texture coordinates two by two for its vertices and read past the end
  // of a shorter vertex index list.
  void check_face_lists(const PlyElement& e, std::uint64_t index, const FaceLists& lists) const {
    if (e.name == "face" && lists.texcoords > 2 * lists.indices)
      fail(where(e, index) + " has " + std::to_string(lists.texcoords) +
           " texture coordinates for " + std::to_string(lists.indices) +
           " vertices (at most two for each)");
  }

  /// "'NAME' element I", built by appending (GCC 12 warns falsely on "literal" + string).
  static std::string where(const PlyElement& e, std::uint64_t index) {
    std::string text(1, '\'');
    text += printable(e.name);
    text += "' element ";
    text += count_text(index);
    return text;
  }

  [[noreturn]] void truncated(const PlyElement& e, std::uint64_t index) const {
    fail("the file ends inside " + where(e, index) + " of " + count_text(e.count) +
         " (truncated or corrupt)");
  }

  std::int64_t list_length(std::size_t at, const PlyProperty& p) const {
    unsigned char raw[4] = {};
    std::memcpy(raw, bytes_.data() + at, p.count_size);
    std::uint32_t value = 0;
    for (std::size_t k = 0; k < p.count_size; ++k) {
      const std::size_t byte = format_ == Format::little_endian ? k : p.count_size - 1 - k;
      value |= static_cast<std::uint32_t>(raw[byte]) << (8 * k);
    }
    if (p.count_signed) {  // sign-extend from count_size bytes
      const unsigned bits = static_cast<unsigned>(8 * p.count_size);
      if (bits < 32 && (value >> (bits - 1)) != 0)
        return static_cast<std::int64_t>(value) - (std::int64_t{1} << bits);
      if (bits == 32) return static_cast<std::int32_t>(value);
    }
    return value;
  }

  void walk_binary() const {
    const std::size_t end = bytes_.size();
    std::size_t pos = body_;
    for (const PlyElement& e : elements_) {
      if (!e.has_list()) {  // fixed-size elements: no need to visit each one
        const std::size_t bytes = e.fixed_bytes();
        if (bytes != 0 && e.count > (end - pos) / bytes) truncated(e, (end - pos) / bytes);
        pos += static_cast<std::size_t>(e.count) * bytes;
        continue;
      }
      for (std::uint64_t i = 0; i < e.count; ++i) {
        FaceLists lists;
        for (const PlyProperty& p : e.properties) {
          if (!p.list) {
            if (end - pos < p.size) truncated(e, i);
            pos += p.size;
            continue;
          }
          if (end - pos < p.count_size) truncated(e, i);
          const std::int64_t length = list_length(pos, p);
          pos += p.count_size;
          if (length < 0) fail(where(e, i) + ": negative list length " + std::to_string(length));
          if (length == 0 && e.name == "face") empty_face(e, i);
          if (static_cast<std::uint64_t>(length) > (end - pos) / p.size)
            fail(where(e, i) + " declares a list of " + std::to_string(length) +
                 " values, more than the rest of the file holds (truncated or corrupt)");
          pos += static_cast<std::size_t>(length) * p.size;
          lists.note(p, length);
        }
        check_face_lists(e, i, lists);
      }
    }
  }

  // ASCII PLY puts one element on a line; a line with fewer values than its properties need is
  // a truncated or corrupt file (Assimp would read the missing values as zeros).
  void walk_ascii() const {
    LineReader lines(bytes_, body_);
    for (const PlyElement& e : elements_)
      for (std::uint64_t i = 0; i < e.count; ++i) {
        std::string_view line;
        std::vector<std::string_view> w;
        do {
          if (!lines.next(line)) truncated(e, i);
          // Assimp's reader does not take a form feed or a vertical tab for a separator as this
          // check does: "2\f 1" became other indices, a degenerate face or an aborting assert in
          // its triangulation (fuzzing). Values are separated by spaces and tabs.
          if (const int c = control_character(line); c >= 0)
            fail(where(e, i) + " (line " + count_text(header_lines_ + lines.number()) +
                 ") holds a control character (byte " + std::to_string(c) + ")");
          w = words(line);
        } while (w.empty());
        std::size_t next = 0;
        FaceLists lists;
        for (const PlyProperty& p : e.properties) {
          if (next >= w.size()) short_line(e, i, lines.number(), w.size());
          if (!p.list) {
            if (!real_number(w[next])) not_a_number(e, i, lines.number(), w[next]);
            ++next;
            continue;
          }
          long long length = 0;
          if (!whole_number(w[next], length) || length < 0)
            fail(where(e, i) + " (line " + count_text(header_lines_ + lines.number()) +
                 "): bad list length '" + printable(w[next]) + "'");
          if (length == 0 && e.name == "face") empty_face(e, i);
          ++next;
          if (static_cast<std::uint64_t>(length) > w.size() - next)
            short_line(e, i, lines.number(), w.size());
          for (std::size_t k = next; k < next + static_cast<std::size_t>(length); ++k)
            if (!real_number(w[k])) not_a_number(e, i, lines.number(), w[k]);
          next += static_cast<std::size_t>(length);
          lists.note(p, length);
        }
        check_face_lists(e, i, lists);
      }
  }

  // Assimp 5.2 leaked on a value that is not a number (it read the rest as zeros).
  [[noreturn]] void not_a_number(const PlyElement& e, std::uint64_t index, std::size_t line,
                                 std::string_view word) const {
    fail(where(e, index) + " (line " + count_text(header_lines_ + line) + "): '" +
         printable(std::string(word), 40) + "' is not a number");
  }

  // Assimp 5.2 aborted (an ai_assert in its triangulation) on a face without vertices.
  [[noreturn]] void empty_face(const PlyElement& e, std::uint64_t index) const {
    fail(where(e, index) + " lists no vertices");
  }

  [[noreturn]] void short_line(const PlyElement& e, std::uint64_t index, std::size_t line,
                               std::size_t values) const {
    fail(where(e, index) + " (line " + count_text(header_lines_ + line) + ") has " +
         count_text(values) + " values, fewer than its properties need (truncated or corrupt)");
  }

  const std::string& path_;
  std::string_view bytes_;
  Format format_ = Format::ascii;
  std::vector<PlyElement> elements_;
  std::size_t body_ = 0;
  std::size_t header_lines_ = 0;
};

// ---- OFF ----

// Assimp clamps an out-of-range OFF index to the last vertex: check every face.
void check_off(const std::string& path, std::string_view bytes) {
  const auto fail = [&](const std::string& problem) { throw FileError(path, problem); };
  LineReader lines(bytes, 0);
  std::string_view line;
  std::vector<std::string_view> w;
  const auto next_content = [&]() {
    while (lines.next(line)) {
      if (const int c = control_character(line); c >= 0)
        fail("line " + std::to_string(lines.number()) + " holds a control character (byte " +
             std::to_string(c) + "; lines end in \\n or \\r\\n, spaces or tabs separate words)");
      w = words(line);
      if (!w.empty() && w[0].front() != '#') return true;
    }
    return false;
  };
  if (!next_content()) return;  // the importer reports the empty file
  // The keyword: OFF, or a variant [ST][C][N][4][n]OFF whose vertex lines hold more than the
  // position (colours, normals, a 4th coordinate, a dimension line first): their counts are
  // checked, their lines left to the importer. Assimp reads the count right after the keyword's
  // letters, so "OFF771095571095509" declared 2^32-wrapped vertices (it asked for 35 GB).
  bool variant = false;
  if (w[0].find("OFF") != std::string_view::npos) {
    const std::string_view keyword = w[0];
    std::size_t i = 0;
    if (keyword.substr(i, 2) == "ST") i += 2;
    for (const char flag : {'C', 'N', '4'})
      if (i < keyword.size() && keyword[i] == flag) ++i;
    const bool dimension = i < keyword.size() && keyword[i] == 'n';
    if (dimension) ++i;
    if (keyword.substr(i) != "OFF")
      fail("the header's keyword '" + printable(std::string(keyword), 40) +
           "' is not OFF or one of its variants ([ST][C][N][4][n]OFF, then a space)");
    variant = keyword != "OFF";
    w.erase(w.begin());
    if (w.empty() && !next_content()) return;
    if (dimension) {  // nOFF: the dimension comes before the counts
      w.erase(w.begin());
      if (w.empty() && !next_content()) return;
    }
  }
  long long vertices = 0, faces = 0;
  // Assimp reads the counts as words wherever they stand: a count line "3004073709551" took the
  // next line's digits as the face count after a 2^32-wrapped vertex count (2 GB and more).
  if (w.size() < 2)
    fail("the header's count line '" + printable(std::string(line), 40) +
         "' needs the vertex and the face count");
  // Assimp read "004073709551-15" as 4073709551 faces and allocated 65 GB for them.
  if (!whole_number(w[0], vertices) || !whole_number(w[1], faces))
    fail("the header's vertex and face counts '" + printable(std::string(w[0]), 40) + " " +
         printable(std::string(w[1]), 40) + "' are not whole numbers");
  if (vertices < 0 || faces < 0 ||
      6.0 * static_cast<double>(vertices) + 8.0 * static_cast<double>(faces) >
          static_cast<double>(bytes.size()))
    fail("the header declares " + std::to_string(vertices) + " vertices and " +
         std::to_string(faces) + " faces, more than the file can hold (truncated or corrupt)");
  if (variant) return;
  for (long long v = 0; v < vertices; ++v) {
    if (!next_content())
      fail("the file ends after " + std::to_string(v) + " of " + std::to_string(vertices) +
           " vertices (truncated)");
    if (w.size() < 3)
      fail("vertex " + std::to_string(v) + " (line " + std::to_string(lines.number()) +
           ") has fewer than 3 coordinates");
  }
  for (long long f = 0; f < faces; ++f) {
    if (!next_content())
      fail("the file ends after " + std::to_string(f) + " of " + std::to_string(faces) +
           " faces (truncated)");
    const std::string where =
        "face " + std::to_string(f) + " (line " + std::to_string(lines.number()) + ")";
    long long corners = 0;
    if (!whole_number(w[0], corners) || corners < 1)
      fail(where + ": bad vertex count '" + printable(w[0]) + "'");
    if (static_cast<std::size_t>(corners) > w.size() - 1)
      fail(where + " declares " + std::to_string(corners) + " vertices but lists " +
           std::to_string(w.size() - 1) + " (truncated or corrupt)");
    for (long long k = 1; k <= corners; ++k) {
      long long index = 0;
      if (!whole_number(w[static_cast<std::size_t>(k)], index) || index < 0 || index >= vertices)
        fail(where + " refers to vertex '" + printable(w[static_cast<std::size_t>(k)]) +
             "', the file has vertices 0 to " + std::to_string(vertices - 1));
    }
  }
}

// ---- STL ----

/// A number word as Assimp's fast_atof reads it whole: a sign, then nan, inf or infinity (any
/// case), or digits with an optional decimal mark and digits (or the mark and digits) and an
/// optional exponent with digits, at most 15 significant integer and exponent digits (more
/// overflow its reader). Anything else (hex, "1e", "1.5x", "1,") makes Assimp throw, or stop
/// inside the word and read the rest as the next number.
bool stl_number(std::string_view word) {
  if (word.empty() || word.size() > kMaxNumberLength) return false;
  std::size_t i = 0;
  if (word[i] == '+' || word[i] == '-') ++i;
  const auto equals_ignoring_case = [](std::string_view text, std::string_view lower) {
    if (text.size() != lower.size()) return false;
    for (std::size_t k = 0; k < text.size(); ++k)
      if ((text[k] | 0x20) != lower[k]) return false;
    return true;
  };
  const std::string_view special = word.substr(i);
  if (equals_ignoring_case(special, "nan") || equals_ignoring_case(special, "inf") ||
      equals_ignoring_case(special, "infinity"))
    return true;
  const auto digits = [&] {
    const std::size_t start = i;
    while (i < word.size() && word[i] >= '0' && word[i] <= '9') ++i;
    return i - start;
  };
  const std::size_t integer = digits();
  std::size_t fraction = 0;
  // '.' or ',' (fast_atof reads a comma as a decimal mark, but only before a digit)
  if (i < word.size() && (word[i] == '.' || (word[i] == ',' && i + 1 < word.size() &&
                                             word[i + 1] >= '0' && word[i + 1] <= '9'))) {
    ++i;
    fraction = digits();
  }
  if ((integer == 0 && fraction == 0) || integer_digits(word) > kMaxIntegerDigits) return false;
  if (i < word.size() && (word[i] == 'e' || word[i] == 'E')) {
    ++i;
    if (i < word.size() && (word[i] == '+' || word[i] == '-')) ++i;
    const std::size_t start = i;
    if (digits() == 0 || integer_digits(word.substr(start)) > kMaxIntegerDigits) return false;
  }
  return i == word.size();
}

/// Assimp's name buffer (aiString): a longer solid name makes its STL importer throw.
constexpr std::size_t kMaxStlName = 1023;

// Assimp's ASCII STL importer reads words, not lines, and throws on anything it cannot parse,
// leaking the mesh and node it allocated for the solid: a facet without "normal" and three
// numbers (the normals then outnumber the vertices), a facet with fewer than 3 vertices, a
// number it cannot read, a name too long. It also drops a fourth vertex silently, and reads a
// keyword hidden in a solid's name. So an ASCII STL must follow the format's grammar line by
// line: "solid [name]", then facets of "facet normal n n n", "outer loop", three "vertex x y z",
// "endloop", "endfacet", then "endsolid [name]"; blank lines anywhere after the first line, and
// more solids after the first.
void check_ascii_stl(const std::string& path, std::string_view bytes) {
  const auto fail = [&](const std::string& problem) { throw FileError(path, problem); };
  enum class Expect { solid, facet, outer_loop, vertex, endloop, endfacet };
  Expect expect = Expect::solid;
  std::size_t solids = 0, facets_in_solid = 0, facet = 0, corners = 0, solid_line = 0;
  LineReader lines(bytes, 0);
  std::string_view line;
  std::size_t begin = 0;  // of the line
  const auto at = [&] { return " (line " + count_text(lines.number()) + ")"; };
  const auto in_facet = [&] { return "ASCII STL facet " + count_text(facet) + at(); };
  const auto numbers_follow = [&](const std::vector<std::string_view>& w, std::size_t first) {
    return w.size() == first + 3 && stl_number(w[first]) && stl_number(w[first + 1]) &&
           stl_number(w[first + 2]);
  };
  for (; lines.next(line); begin = lines.position()) {
    if (const int c = control_character(line); c >= 0)
      fail("ASCII STL" + at() + " holds a control character (byte " + count_text(c) +
           "; lines end in \\n or \\r\\n, spaces or tabs separate words)");
    const std::vector<std::string_view> w = words(line);
    if (w.empty()) {
      if (lines.number() == 1) fail("ASCII STL: the first line must begin with 'solid'");
      continue;
    }
    const std::string_view word = w[0];
    switch (expect) {
      case Expect::solid:
        if (word != "solid")
          fail(solids == 0 ? std::string("ASCII STL: the first line must begin with 'solid'")
                           : "ASCII STL" + at() + ": '" + printable(word) +
                                 "' after 'endsolid', where only another 'solid' may follow");
        if (lines.number() > 1) {
          // Assimp reads a further solid only if the rest of the file does not look like a
          // binary STL (its size 84 + 50 x the count at byte 80 of the rest), else drops it.
          const std::string_view from =
              bytes.substr(begin + static_cast<std::size_t>(word.data() - line.data()));
          if (from.size() >= 84) {
            std::uint32_t count = 0;
            std::memcpy(&count, from.data() + 80, 4);
            if (static_cast<std::uint32_t>(count * 50u + 84u) == from.size())
              fail("ASCII STL" + at() +
                   ": the importer would read this solid and the rest as a binary STL");
          }
        }
        for (std::size_t k = 1; k < w.size(); ++k) {
          if (w[k] == "facet" || w[k] == "vertex" || w[k].substr(0, 8) == "endsolid")
            fail("ASCII STL" + at() + ": the solid's name holds the keyword '" + printable(w[k]) +
                 "'");
        }
        if (w.size() > 1 && w[1].size() > kMaxStlName)
          fail("ASCII STL" + at() + ": the solid's name has " + count_text(w[1].size()) +
               " characters, the importer reads at most " + count_text(kMaxStlName));
        ++solids;
        facets_in_solid = 0;
        solid_line = lines.number();
        expect = Expect::facet;
        break;
      case Expect::facet:
        if (word == "endsolid") {
          if (facets_in_solid == 0)
            fail("ASCII STL solid " + count_text(solids) + " (line " + count_text(solid_line) +
                 ") has no facets");
          expect = Expect::solid;
          break;
        }
        if (word != "facet")
          fail("ASCII STL" + at() + ": '" + printable(word) +
               "' where 'facet' or 'endsolid' was expected");
        ++facet;
        ++facets_in_solid;
        if (w.size() < 2 || w[1] != "normal")
          fail(in_facet() + ": 'facet' must be followed by 'normal' and three numbers");
        if (!numbers_follow(w, 2)) fail(in_facet() + ": a facet normal needs three numbers");
        expect = Expect::outer_loop;
        break;
      case Expect::outer_loop:
        if (w.size() != 2 || word != "outer" || w[1] != "loop")
          fail(in_facet() + ": 'outer loop' expected after 'facet normal'");
        corners = 0;
        expect = Expect::vertex;
        break;
      case Expect::vertex:
      case Expect::endloop:
        if (word == "vertex") {
          if (++corners > 3)
            fail(in_facet() + " has " + count_text(corners) + " vertices, a facet has 3");
          if (!numbers_follow(w, 1)) fail(in_facet() + ": a vertex needs three numbers");
          if (corners == 3) expect = Expect::endloop;
          break;
        }
        if (word == "endloop" && w.size() == 1 && corners == 3) {
          expect = Expect::endfacet;
          break;
        }
        if (word == "endloop")
          fail(in_facet() + (w.size() == 1
                                 ? " has " + count_text(corners) + " vertices, a facet has 3"
                                 : ": text after 'endloop'"));
        fail(in_facet() + ": '" + printable(word) + "' where 'vertex' or 'endloop' was expected");
        break;
      case Expect::endfacet:
        if (w.size() != 1 || word != "endfacet")
          fail(in_facet() + ": 'endfacet' expected after 'endloop'");
        expect = Expect::facet;
        break;
    }
  }
  if (expect == Expect::solid && solids == 0) fail("ASCII STL: no 'solid'");
  if (expect == Expect::facet)
    fail("ASCII STL: the file ends before 'endsolid' of solid " + count_text(solids) +
         " (truncated)");
  if (expect != Expect::solid) fail(in_facet() + ": the file ends inside the facet (truncated)");
}

// Assimp reads a file as binary STL only when its size is exactly 84 + 50 x the declared count,
// and otherwise as ASCII, so a truncated binary file fails with a puzzling message (or one
// quoting the binary header); an ASCII facet with four vertices silently loses one.
void check_stl(const std::string& path, std::string_view bytes) {
  const auto fail = [&](const std::string& problem) { throw FileError(path, problem); };
  const std::size_t size = bytes.size();
  if (size >= 84) {
    std::uint32_t count = 0;
    for (int k = 0; k < 4; ++k)
      count |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[80 + k])) << (8 * k);
    if (84 + 50 * std::uint64_t{count} == size) return;  // a well-formed binary STL
    // Assimp computes the size in 32 bits: a count for which that wraps around to the size
    // would be read as binary, its triangles allocated.
    if (static_cast<std::uint32_t>(84u + 50u * count) == size)
      fail("binary STL: the header declares " + count_text(count) + " triangles (" +
           count_text(84 + 50 * std::uint64_t{count}) + " bytes), the file has " +
           count_text(size) + " bytes (truncated or corrupt)");
    const auto start = bytes.find_first_not_of(" \t\r\n");
    const bool ascii = start != std::string_view::npos && bytes.substr(start, 5) == "solid" &&
                       bytes.find('\0') == std::string_view::npos;
    if (!ascii)
      fail("binary STL: the header declares " + count_text(count) + " triangles (" +
           count_text(84 + 50 * std::uint64_t{count}) + " bytes), the file has " +
           count_text(size) + " bytes (truncated or corrupt)");
  } else {
    const auto start = bytes.find_first_not_of(" \t\r\n");
    if (start == std::string_view::npos || bytes.substr(start, 5) != "solid")
      fail("not an STL file: too short for a binary STL (84-byte header) and no ASCII 'solid'");
  }
  check_ascii_stl(path, bytes);
}

// ---- glTF ----

/// Every base64 data URI holds only base64 characters: Assimp 5.2 leaked its decode buffer on
/// any other byte.
void check_data_uris(const std::string& path, std::string_view json) {
  // Assimp keeps the offsets of a data URI's parts (media type, charset, base64, data) in a
  // signed char each: past 127 bytes they wrap, the data pointer lands before the URI, and the
  // decoder threw on the bytes there and leaked (a 140-character media type, from fuzzing).
  constexpr std::string_view kScheme = "\"data:";
  constexpr std::size_t kMaxHeader = 126;  ///< the comma's offset in the URI, at most
  for (std::size_t at = json.find(kScheme); at != std::string_view::npos;
       at = json.find(kScheme, at + 1)) {
    const std::size_t uri = at + 1;
    const std::size_t comma = json.find_first_of(",\"", uri + 5);
    if (comma != std::string_view::npos && json[comma] == ',' && comma - uri > kMaxHeader)
      throw FileError(path, "a data URI's header (before its comma) has " +
                                std::to_string(comma - uri) + " characters, more than the " +
                                std::to_string(kMaxHeader) + " the importer reads right");
  }
  constexpr std::string_view kMarker = ";base64,";
  for (std::size_t at = json.find(kMarker); at != std::string_view::npos;
       at = json.find(kMarker, at + 1)) {
    const std::size_t begin = at + kMarker.size();
    std::size_t end = begin;
    while (end < json.size() && json[end] != '"') {
      const char c = json[end];
      const bool base64 = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') ||
                          (c >= '0' && c <= '9') || c == '+' || c == '/' || c == '=';
      if (!base64)
        throw FileError(path, "a base64 data URI holds a byte that is not base64 (offset " +
                                  std::to_string(end) + ")");
      ++end;
    }
  }
}

/// glTF's accessor component types: signed and unsigned byte and short, unsigned int, float.
bool is_component_type(std::uint64_t type) {
  return (type >= 5120 && type <= 5123) || type == 5125 || type == 5126;
}

/// The accessor `reference` names: an index into the "accessors" array (glTF 2) or a key of the
/// "accessors" object (glTF 1); null when there is none.
const nlohmann::json* find_accessor(const nlohmann::json& document,
                                    const nlohmann::json& reference) {
  const auto accessors = document.find("accessors");
  if (accessors == document.end()) return nullptr;
  if (accessors->is_array() && reference.is_number_unsigned()) {
    const auto index = reference.get<std::uint64_t>();
    return index < accessors->size() ? &(*accessors)[index] : nullptr;
  }
  if (accessors->is_object() && reference.is_string()) {
    const auto found = accessors->find(reference.get<std::string>());
    return found == accessors->end() ? nullptr : &*found;
  }
  return nullptr;
}

/// glTF's JSON, before Assimp reads it: it must be JSON, and every mesh primitive must name its
/// accessors as the format requires, with enough vertices for its mode. Assimp 5.2 sized a
/// triangle strip's or fan's faces as count - 2 and a line strip's as count - 1, unchecked (a
/// strip of one vertex asked for 64 GB), dereferenced a missing POSITION accessor (a null
/// pointer, for a line loop with indices), and leaked on indices that are not scalars.
void check_gltf_json(const std::string& path, std::string_view json) {
  const auto fail = [&](const std::string& problem) { throw FileError(path, problem); };
  // A GLB's JSON chunk is padded to 4 bytes; some writers pad with NULs instead of spaces.
  while (!json.empty() && json.back() == '\0') json.remove_suffix(1);
  const nlohmann::json document = nlohmann::json::parse(json.begin(), json.end(), nullptr, false);
  if (document.is_discarded()) fail("glTF: its JSON does not parse");
  if (!document.is_object()) fail("glTF: its JSON is not an object");
  const auto meshes = document.find("meshes");
  if (meshes == document.end() || !meshes->is_structured()) return;
  const auto text = [](const nlohmann::json* value) {
    return value == nullptr ? std::string("none") : printable(value->dump(), 40);
  };
  const auto member = [](const nlohmann::json& object, const char* key) -> const nlohmann::json* {
    if (!object.is_object()) return nullptr;
    const auto found = object.find(key);
    return found == object.end() ? nullptr : &*found;
  };
  std::size_t mesh_number = 0;
  for (const auto& mesh : *meshes) {
    ++mesh_number;
    const nlohmann::json* primitives = member(mesh, "primitives");
    if (primitives == nullptr || !primitives->is_array()) continue;
    std::size_t primitive_number = 0;
    for (const auto& primitive : *primitives) {
      ++primitive_number;
      if (!primitive.is_object()) continue;
      const std::string where = "glTF: primitive " + std::to_string(primitive_number) +
                                " of mesh " + std::to_string(mesh_number);
      // The accessor a primitive's member names, which must exist.
      const auto accessor_of = [&](const nlohmann::json& reference, const std::string& role) {
        const nlohmann::json* accessor = find_accessor(document, reference);
        if (accessor == nullptr || !accessor->is_object())
          fail(where + ": its " + role + " accessor " + text(&reference) + " does not exist");
        return accessor;
      };
      const nlohmann::json* position = nullptr;
      const nlohmann::json* attributes = member(primitive, "attributes");
      if (attributes != nullptr) position = member(*attributes, "POSITION");
      if (position == nullptr) fail(where + " has no POSITION attribute (its vertices)");
      // Every attribute's accessor exists and has a component type, as the format requires:
      // without one Assimp skipped the accessor's size check and read a line loop's vertices
      // through a null pointer (fuzzing: a GLB whose POSITION accessor lacked componentType).
      if (attributes->is_object())
        for (const auto& [name, reference] : attributes->items()) {
          const nlohmann::json* component = member(*accessor_of(reference, name), "componentType");
          if (component == nullptr || !component->is_number_unsigned() ||
              !is_component_type(component->get<std::uint64_t>()))
            fail(where + ": its " + printable(name, 40) + " accessor's componentType is " +
                 text(component) + ", not one of glTF's (5120-5123, 5125, 5126)");
        }
      const nlohmann::json* vertices = accessor_of(*position, "POSITION");
      if (const nlohmann::json* type = member(*vertices, "type");
          type == nullptr || *type != "VEC3")
        fail(where + ": its POSITION accessor's type is " + text(type) + ", not \"VEC3\"");
      if (const nlohmann::json* component = member(*vertices, "componentType");
          component == nullptr || *component != 5126)
        fail(where + ": its POSITION accessor's componentType is " + text(component) +
             ", not 5126 (float), as the format requires");
      const nlohmann::json* counted = vertices;
      if (const nlohmann::json* indices = member(primitive, "indices")) {
        counted = accessor_of(*indices, "indices");
        const nlohmann::json* type = member(*counted, "type");
        const nlohmann::json* component = member(*counted, "componentType");
        if (type == nullptr || *type != "SCALAR")
          fail(where + ": its indices accessor's type is " + text(type) + ", not \"SCALAR\"");
        // Unsigned byte, short or int.
        if (component == nullptr || !component->is_number_unsigned() ||
            (*component != 5121 && *component != 5123 && *component != 5125))
          fail(where + ": its indices' componentType is " + text(component) +
               ", not an unsigned integer type (5121, 5123 or 5125)");
      }
      const nlohmann::json* mode = member(primitive, "mode");
      if (mode == nullptr || !mode->is_number()) continue;
      const double kind = mode->get<double>();
      // 3 line strip, 5 triangle strip, 6 triangle fan: the modes whose face count is the
      // vertex count less something.
      if (kind != 3 && kind != 5 && kind != 6) continue;
      const std::uint64_t needed = kind == 3 ? 2 : 3;
      const std::string shape = kind == 3   ? "line strip"
                                : kind == 5 ? "triangle strip"
                                            : "triangle fan";
      const nlohmann::json* count = member(*counted, "count");
      if (count == nullptr || !count->is_number_unsigned() || count->get<std::uint64_t>() < needed)
        fail(where + " is a " + shape + " of " +
             (count != nullptr && count->is_number() ? count->dump() : std::string("no")) +
             " vertices; it needs at least " + std::to_string(needed));
    }
  }
}

/// GLB: a 12-byte header ("glTF", version, total length) and chunks of (length, type, data).
/// Assimp allocated whatever a chunk length declared (4 GB for a 600-byte file).
void check_glb(const std::string& path, std::string_view bytes) {
  const auto fail = [&](const std::string& problem) { throw FileError(path, problem); };
  const auto u32 = [&](std::size_t at) {
    std::uint32_t value = 0;
    for (int k = 0; k < 4; ++k)
      value |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + k])) << (8 * k);
    return value;
  };
  // Assimp's importer read a file starting "GlTF" too, and ran past its end (heap overflow).
  if (bytes.size() < 12 || bytes.substr(0, 4) != "glTF")
    fail("not a GLB file: it does not start with a 12-byte header beginning 'glTF'");
  if (u32(8) != bytes.size())
    fail("GLB: the header declares " + count_text(u32(8)) + " bytes, the file has " +
         count_text(bytes.size()) + " (truncated or corrupt)");
  for (std::size_t at = 12; at < bytes.size();) {
    if (bytes.size() - at < 8) fail("GLB: the file ends inside a chunk header");
    const std::uint64_t length = u32(at);
    if (length > bytes.size() - at - 8)
      fail("GLB: a chunk declares " + count_text(length) + " bytes, more than the file holds");
    if (at == 12) {  // the JSON chunk
      check_data_uris(path, bytes.substr(at + 8, length));
      check_gltf_json(path, bytes.substr(at + 8, length));
    }
    at += 8 + length;
  }
}

}  // namespace

void prescan_mesh_file(const std::string& path, const std::string& ext) {
  if (ext != ".ply" && ext != ".off" && ext != ".stl" && ext != ".gltf" && ext != ".glb") return;
  const std::string bytes = read_file(path);
  if (ext == ".gltf" && bytes.substr(0, 4) == "glTF")
    check_glb(path, bytes);  // a binary glTF under the text format's extension
  else if (ext == ".gltf") {
    check_data_uris(path, bytes);
    check_gltf_json(path, bytes);
  } else if (ext == ".glb")
    check_glb(path, bytes);
  else if (ext == ".ply")
    PlyCheck(path, bytes).run();
  else if (ext == ".off")
    check_off(path, bytes);
  else
    check_stl(path, bytes);
}

}  // namespace graspmap::detail
