// The OBJ reader: one buffered pass over the file, vertices and triangles straight into the
// arrays TriangleMesh takes. It replaced Assimp for OBJ (issue 23): Assimp copied every face
// corner into a vertex of its own (3.9 million of them for a 1.3M-triangle sphere, then merged
// again by the cleaning), its read step held the set-up's peak (416 MB in session 16), and it
// leaked on malformed files.
//
// The meshes are the ones Assimp 5.2 gave after cleaning, bit for bit, so results and grasp
// maps (tied to the mesh's content hash) stay valid:
// - numbers are read as Assimp's fast_atof read them, in float (integer part, at most 15
//   fraction digits through a double, then the power of ten), not rounded correctly;
// - vertices are numbered in the order the faces first name them (Assimp's corner copies merged
//   by the cleaning keep that order), unused ones are left out and counted;
// - triangles keep their corners, quads are split as aiProcess_Triangulate splits them (a fan
//   from the first concave corner, found in float), groups of faces come in Assimp's mesh order.
// Polygons of five or more corners are ear-clipped here as Assimp's earcut clipped them on
// every polygon tried (331 of 5 to 100 corners: convex, concave, non-planar, with collinear and
// repeated corners; for convex ones the fan from the last corner); earcut's later passes for
// polygons that are not simple are not reproduced (docs/ARCHITECTURE.md, mesh).

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <numeric>
#include <string>
#include <string_view>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "graspmap/core/error.hpp"
#include "graspmap/core/text.hpp"
#include "mesh_readers.hpp"

namespace graspmap::detail {

namespace {

/// Tokens longer than this, or with more integer digits, are refused as before (Assimp split
/// longer ones and overflowed on more digits; no real coordinate needs them).
constexpr std::size_t kMaxNumberLength = 64;
constexpr std::size_t kMaxIntegerDigits = 15;
/// Ear clipping is quadratic in the corners: a bound keeps a hostile face from taking hours.
constexpr std::size_t kMaxPolygonCorners = 4096;
/// Assimp reads at most this many fraction digits (AI_FAST_ATOF_RELAVANT_DECIMALS).
constexpr std::size_t kFractionDigits = 15;
constexpr double kPowersOfTen[kFractionDigits + 1] = {0.0,   0.1,   0.01,  0.001, 1e-4,  1e-5,
                                                      1e-6,  1e-7,  1e-8,  1e-9,  1e-10, 1e-11,
                                                      1e-12, 1e-13, 1e-14, 1e-15};

using Float3 = std::array<float, 3>;

bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

/// The digits of [begin, end) as a whole number (false on overflow).
bool digits_value(const char* begin, const char* end, std::uint64_t& value) {
  value = 0;
  if (begin == end) return true;
  const auto [stop, error] = std::from_chars(begin, end, value);
  return error == std::errc() && stop == end;
}

bool equals_ignoring_case(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return (x | 0x20) == (y | 0x20);
         });
}

/// Significant digits before the decimal point or exponent ("007.5e3": 1).
std::size_t integer_digits(std::string_view word) {
  std::size_t i = 0;
  if (i < word.size() && (word[i] == '+' || word[i] == '-')) ++i;
  while (i < word.size() && word[i] == '0') ++i;
  std::size_t digits = 0;
  while (i < word.size() && is_digit(word[i])) ++i, ++digits;
  return digits;
}

/// A decimal number (sign, digits, '.', digits, exponent; nan and inf) as Assimp's
/// fast_atoreal_move<float> computes it; false when the token is not wholly such a number.
bool read_float(std::string_view token, float& out) {
  const char* c = token.data();
  const char* const end = c + token.size();
  const bool negative = c != end && *c == '-';
  if (c != end && (*c == '-' || *c == '+')) ++c;
  const std::string_view rest(c, static_cast<std::size_t>(end - c));
  if (equals_ignoring_case(rest, "nan")) {
    out = std::numeric_limits<float>::quiet_NaN();
    return true;
  }
  if (equals_ignoring_case(rest, "inf") || equals_ignoring_case(rest, "infinity")) {
    out =
        negative ? -std::numeric_limits<float>::infinity() : std::numeric_limits<float>::infinity();
    return true;
  }
  const char* const int_begin = c;
  while (c != end && is_digit(*c)) ++c;
  const char* const int_end = c;
  const char* frac_begin = c;
  if (c != end && *c == '.') frac_begin = ++c;
  while (c != end && is_digit(*c)) ++c;
  const char* const frac_end = c;
  if (int_begin == int_end && frac_begin == frac_end) return false;
  std::uint64_t value = 0;
  if (!digits_value(int_begin, int_end, value)) return false;
  float f = static_cast<float>(value);
  if (frac_begin != frac_end) {
    const std::size_t digits = std::min<std::size_t>(frac_end - frac_begin, kFractionDigits);
    digits_value(frac_begin, frac_begin + digits, value);
    f += static_cast<float>(static_cast<double>(value) * kPowersOfTen[digits]);
  }
  if (c != end && (*c == 'e' || *c == 'E')) {
    ++c;
    const bool negative_exponent = c != end && *c == '-';
    if (c != end && (*c == '-' || *c == '+')) ++c;
    const char* const exp_begin = c;
    while (c != end && is_digit(*c)) ++c;
    if (exp_begin == c) return false;
    // An exponent past 64 bits is past float's range either way.
    float exponent = digits_value(exp_begin, c, value) ? static_cast<float>(value) : 1e30f;
    if (negative_exponent) exponent = -exponent;
    f *= std::pow(10.0f, exponent);
  }
  if (c != end) return false;
  out = negative ? -f : f;
  return true;
}

/// A whole number, a sign allowed.
bool whole_number(std::string_view word, long long& value) {
  if (!word.empty() && word.front() == '+') word.remove_prefix(1);
  const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
  return !word.empty() && error == std::errc() && end == word.data() + word.size();
}

/// Hands out a file's lines (without their '\n' or '\r\n'), a line ending in a backslash joined
/// with the next as Assimp joined them (the backslash and the line end dropped), read in blocks
/// so that the file is never held whole.
class LineSource {
 public:
  explicit LineSource(const std::string& path)
      : path_(path), file_(std::fopen(path.c_str(), "rb")) {
    if (!file_) throw FileError(path, std::string("cannot open: ") + std::strerror(errno));
    buffer_.resize(1 << 20);
  }

  /// The next logical line, false at the end of the file.
  bool next(std::string_view& line) {
    std::string_view physical;
    if (!next_physical(physical)) return false;
    first_line_ = physical_lines_;
    if (physical.empty() || physical.back() != '\\') {
      line = physical;
      return true;
    }
    joined_.assign(physical.data(), physical.size() - 1);
    while (next_physical(physical)) {
      const bool more = !physical.empty() && physical.back() == '\\';
      joined_.append(physical.data(), physical.size() - (more ? 1 : 0));
      if (!more) break;
    }
    line = joined_;
    return true;
  }
  /// The number of the current line's first physical line, from 1.
  std::size_t line_number() const { return first_line_; }

 private:
  bool next_physical(std::string_view& line) {
    while (true) {
      const char* const start = buffer_.data() + begin_;
      const void* newline = std::memchr(start, '\n', end_ - begin_);
      if (newline != nullptr || (eof_ && begin_ < end_)) {
        const char* const stop =
            newline != nullptr ? static_cast<const char*>(newline) : buffer_.data() + end_;
        line = std::string_view(start, static_cast<std::size_t>(stop - start));
        begin_ = static_cast<std::size_t>(stop - buffer_.data()) + (newline != nullptr ? 1 : 0);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        ++physical_lines_;
        return true;
      }
      if (eof_) return false;
      refill();
    }
  }
  /// Moves the unfinished line to the front (growing the buffer when it fills it) and reads on.
  void refill() {
    std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
    if (end_ == buffer_.size()) buffer_.resize(2 * buffer_.size());
    const std::size_t got =
        std::fread(buffer_.data() + end_, 1, buffer_.size() - end_, file_.get());
    if (got == 0) {
      if (std::ferror(file_.get())) throw FileError(path_, "read error");
      eof_ = true;
    }
    end_ += got;
  }

  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  const std::string& path_;
  std::unique_ptr<std::FILE, Closer> file_;
  std::vector<char> buffer_;
  std::size_t begin_ = 0, end_ = 0;
  bool eof_ = false;
  std::size_t physical_lines_ = 0, first_line_ = 0;
  std::string joined_;
};

/// Splits a line into words at spaces and tabs; a word starting with '#' ends the line.
class Words {
 public:
  explicit Words(std::string_view line) : line_(line) {}
  bool next(std::string_view& word) {
    while (pos_ < line_.size() && (line_[pos_] == ' ' || line_[pos_] == '\t')) ++pos_;
    if (pos_ == line_.size() || line_[pos_] == '#') return false;
    const std::size_t begin = pos_;
    while (pos_ < line_.size() && line_[pos_] != ' ' && line_[pos_] != '\t') ++pos_;
    word = line_.substr(begin, pos_ - begin);
    return true;
  }
  /// The rest of the line after the words read, without surrounding blanks.
  std::string_view rest() const {
    const std::size_t begin = std::min(line_.find_first_not_of(" \t", pos_), line_.size());
    const std::size_t last = line_.find_last_not_of(" \t");
    return last == std::string_view::npos || last < begin ? std::string_view()
                                                          : line_.substr(begin, last + 1 - begin);
  }

 private:
  std::string_view line_;
  std::size_t pos_ = 0;
};

/// Assimp's grouping of faces into meshes, which fixes the order of the faces in its scene:
/// the objects in the order they were made, each object's meshes in the order they were
/// attached to it. `o NAME` makes an object or makes an earlier one of that name current (its
/// faces still go to the current mesh), `g NAME` always makes a new object, `usemtl` starts a
/// new mesh when the current one has faces and another material.
class MeshGroups {
 public:
  static constexpr std::uint32_t kNone = UINT32_MAX;

  /// Called before each face, line or point; `faces` is the number of triangles so far.
  void face(std::size_t faces) {
    if (object_ == kNone) make_object("defaultobject");
    if (mesh_ == kNone) make_mesh();
    if (runs_.empty() || runs_.back().mesh != mesh_) runs_.push_back({faces, mesh_});
    meshes_[mesh_].has_faces = true;
  }
  void object(std::string_view name) {
    if (name.empty()) return;
    const auto found = object_names_.find(std::string(name));
    if (found != object_names_.end())
      object_ = found->second;
    else
      make_object(name);
  }
  void group(std::string_view name) {
    if (name == active_group_) return;
    make_object(name);
    active_group_ = name;
  }
  void material(std::string_view name) {
    if (material_ != kNone && materials_[material_] == name) return;
    material_ = material_index(name);
    if (mesh_ == kNone || (meshes_[mesh_].material != kNone &&
                           meshes_[mesh_].material != material_ && meshes_[mesh_].has_faces))
      make_mesh();
    meshes_[mesh_].material = material_;
  }

  /// The order of the triangles in Assimp's scene: the first triangle of each run of faces of
  /// one mesh, runs in scene order (empty when that is the file's order).
  std::vector<std::pair<std::size_t, std::size_t>> scene_order(std::size_t faces) const {
    std::vector<std::uint32_t> rank(meshes_.size(), kNone);
    std::uint32_t next = 0;
    for (const auto& object : objects_)
      for (const std::uint32_t m : object) rank[m] = next++;
    std::vector<std::size_t> order(runs_.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return rank[runs_[a].mesh] < rank[runs_[b].mesh];
    });
    if (std::is_sorted(order.begin(), order.end())) return {};
    std::vector<std::pair<std::size_t, std::size_t>> ranges;  // [first, last) of each run
    for (const std::size_t r : order)
      ranges.emplace_back(runs_[r].first, r + 1 < runs_.size() ? runs_[r + 1].first : faces);
    return ranges;
  }

 private:
  struct Mesh {
    std::uint32_t material = kNone;
    bool has_faces = false;
  };
  struct Run {
    std::size_t first;
    std::uint32_t mesh;
  };
  void make_object(std::string_view name) {
    object_ = static_cast<std::uint32_t>(objects_.size());
    objects_.emplace_back();
    object_names_.emplace(std::string(name), object_);  // the first of a name is found
    make_mesh();
    if (material_ != kNone) meshes_[mesh_].material = material_;
  }
  void make_mesh() {
    mesh_ = static_cast<std::uint32_t>(meshes_.size());
    meshes_.emplace_back();
    if (object_ != kNone) objects_[object_].push_back(mesh_);
  }
  std::uint32_t material_index(std::string_view name) {
    const auto found = material_names_.find(std::string(name));
    if (found != material_names_.end()) return found->second;
    materials_.emplace_back(name);
    return material_names_[materials_.back()] = static_cast<std::uint32_t>(materials_.size() - 1);
  }

  std::vector<std::vector<std::uint32_t>> objects_;
  std::unordered_map<std::string, std::uint32_t> object_names_;
  std::vector<Mesh> meshes_;
  std::vector<std::string> materials_;
  std::unordered_map<std::string, std::uint32_t> material_names_;
  std::vector<Run> runs_;
  std::uint32_t object_ = kNone, mesh_ = kNone, material_ = kNone;
  std::string active_group_;
};

Float3 operator-(const Float3& a, const Float3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
float dot(const Float3& a, const Float3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
/// aiVector3D::Normalize: a zero vector stays zero, else multiplied by 1 / length.
Float3 normalized(Float3 v) {
  const float length = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (length == 0.0f) return v;
  const float inverse = 1.0f / length;
  return {v[0] * inverse, v[1] * inverse, v[2] * inverse};
}

/// aiProcess_Triangulate's quad: a quad has at most one concave corner, and the fan starts
/// there (at corner 0 when none is found), computed in float as Assimp does.
int quad_start(const std::array<Float3, 4>& p) {
  constexpr float kPi = 3.1415926538f;  // AI_MATH_PI_F
  for (int i = 0; i < 4; ++i) {
    const Float3 left = normalized(p[(i + 3) % 4] - p[i]);
    const Float3 diagonal = normalized(p[(i + 2) % 4] - p[i]);
    const Float3 right = normalized(p[(i + 1) % 4] - p[i]);
    if (std::acos(dot(left, diagonal)) + std::acos(dot(right, diagonal)) > kPi) return i;
  }
  return 0;
}

/// Ear clipping of a polygon projected onto the plane of its largest normal component (Newell's
/// normal), starting at corner 0 and going on from each ear's next corner; for a convex polygon
/// that is the fan from the last corner. A polygon with no ear left (not simple) is finished as a
/// fan, where earcut would try its repair passes. Writes corners.size() - 2 triangles to `out`.
void clip_ears(const std::vector<std::uint32_t>& corners,
               const std::vector<Eigen::Vector3d>& points, Face* out) {
  const std::size_t n = corners.size();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& a = points[corners[i]];
    const Eigen::Vector3d& b = points[corners[(i + 1) % n]];
    normal += Eigen::Vector3d((a.y() - b.y()) * (a.z() + b.z()), (a.z() - b.z()) * (a.x() + b.x()),
                              (a.x() - b.x()) * (a.y() + b.y()));
  }
  int axis = 2;
  normal.cwiseAbs().maxCoeff(&axis);
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  const double sign = normal[axis] < 0.0 ? -1.0 : 1.0;  // counter-clockwise seen along the normal
  std::vector<Eigen::Vector2d> q(n);
  for (std::size_t i = 0; i < n; ++i) q[i] = {points[corners[i]][u], sign * points[corners[i]][v]};
  const auto cross = [&](std::size_t a, std::size_t b, std::size_t c) {
    return (q[b] - q[a]).x() * (q[c] - q[a]).y() - (q[b] - q[a]).y() * (q[c] - q[a]).x();
  };
  std::vector<std::size_t> prev(n), next(n);
  for (std::size_t i = 0; i < n; ++i) prev[i] = (i + n - 1) % n, next[i] = (i + 1) % n;
  // As Assimp's earcut decides (all of 331 test polygons give its triangles): a corner is an ear
  // when it does not turn clockwise (a straight corner is one: its empty triangle is dropped by
  // the cleaning) and no other corner lies strictly inside its triangle. A corner on the
  // triangle's edge does not stop it, which can fold the surface (a corner of an L on the
  // diagonal of the ear cut first: a clockwise triangle then covers the overlap).
  const auto is_ear = [&](std::size_t e) {
    const std::size_t a = prev[e], c = next[e];
    if (!(cross(a, e, c) >= 0.0)) return false;
    for (std::size_t p = next[c]; p != a; p = next[p]) {
      if (q[p] == q[a] || q[p] == q[e] || q[p] == q[c]) continue;
      if (cross(a, e, p) > 0.0 && cross(e, c, p) > 0.0 && cross(c, a, p) > 0.0) return false;
    }
    return true;
  };
  std::size_t ear = 0, left = n, misses = 0;
  bool stuck = false;  // a full round found no ear: the rest is cut as a fan
  std::size_t last_first = n;
  const auto emit = [&](std::size_t a, std::size_t b, std::size_t c) {
    // Assimp's n-gon encoding: a triangle starting at the corner the one before started at is
    // rotated (Assimp compares its per-corner vertex copies, so corners, not vertex numbers).
    if (a == last_first) std::tie(a, b, c) = std::make_tuple(c, a, b);
    last_first = a;
    *out++ = {corners[a], corners[b], corners[c]};
  };
  while (left > 3) {
    if (!stuck && !is_ear(ear)) {
      ear = next[ear];
      stuck = ++misses == left;
      continue;
    }
    emit(prev[ear], ear, next[ear]);
    next[prev[ear]] = next[ear];
    prev[next[ear]] = prev[ear];
    ear = next[ear];
    --left;
    misses = 0;
  }
  // The last three corners in their order from the first of them, as earcut gives them.
  std::size_t first = ear;
  if (next[ear] < first) first = next[ear];
  if (prev[ear] < first) first = prev[ear];
  emit(first, next[first], next[next[first]]);
}

class ObjReader {
 public:
  explicit ObjReader(const std::string& path) : path_(path), lines_(path) {}

  RawMesh read() {
    std::string_view line;
    while (lines_.next(line)) read_line(line);
    return finish();
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const { throw FileError(path_, problem); }
  std::string where() const { return " (line " + std::to_string(lines_.line_number()) + ")"; }

  void read_line(std::string_view line) {
    for (const char c : line)
      if (static_cast<unsigned char>(c) < 0x20 && c != '\t')
        fail("a line" + where() + " holds a control character (byte " +
             std::to_string(static_cast<unsigned char>(c)) +
             "; lines end in \\n or \\r\\n, spaces or tabs separate words)");
    Words words(line);
    std::string_view keyword;
    if (!words.next(keyword)) return;
    if (keyword == "v")
      read_vertex(words);
    else if (keyword == "f")
      read_face(words);
    else if (keyword == "l" || keyword == "p") {
      groups_.face(faces_.size());
      ++skipped_primitives_;
    } else if (keyword == "o")
      groups_.object(words.rest());
    else if (keyword == "g")
      groups_.group(words.rest());
    else if (keyword == "usemtl")
      groups_.material(words.rest());
    // Anything else is not geometry we use: vt, vn, vp, s, mtllib, curves and surfaces.
  }

  void read_vertex(Words& words) {
    std::array<std::string_view, 6> tokens;
    std::size_t count = 0;
    for (std::string_view word; words.next(word); ++count)
      if (count < tokens.size()) tokens[count] = word;
    // x y z, x y z w or x y z r g b (the colour is not used).
    if (count != 3 && count != 4 && count != 6)
      fail("a vertex" + where() + " has " + std::to_string(count) +
           " values; a vertex has 3 (x y z), 4 (x y z w) or 6 (x y z r g b)");
    std::size_t& first = count == 6 ? coloured_line_ : plain_line_;
    if (first == 0) first = lines_.line_number();
    if (coloured_line_ != 0 && plain_line_ != 0)
      fail("vertex colours on some vertices only (line " + std::to_string(coloured_line_) +
           " has x y z r g b, line " + std::to_string(plain_line_) +
           " has no colour): every vertex has a colour or none");
    std::array<float, 6> values{};
    for (std::size_t k = 0; k < count; ++k) values[k] = coordinate(tokens[k]);
    Float3 p{values[0], values[1], values[2]};
    if (count == 4) {
      if (values[3] == 0.0f) fail("a vertex" + where() + " has w = 0 (x y z w is divided by w)");
      for (float& x : p) x /= values[3];
    }
    for (float& x : p) {
      if (!std::isfinite(x)) fail("a vertex" + where() + " has a NaN or infinite coordinate");
      x += 0.0f;  // Assimp's scene transform (x + 0) turned -0 into +0
    }
    positions_.push_back(p);
  }

  float coordinate(std::string_view token) const {
    if (token.size() > kMaxNumberLength || integer_digits(token) > kMaxIntegerDigits)
      fail("a coordinate" + where() + " has " + std::to_string(token.size()) +
           " characters, more digits than the importer reads right");
    float value = 0.0f;
    if (!read_float(token, value))
      fail("a coordinate" + where() + " is not a number: '" + printable(std::string(token), 40) +
           "'");
    return value;
  }

  void read_face(Words& words) {
    corners_.clear();
    for (std::string_view word; words.next(word);) corners_.push_back(corner(word));
    if (corners_.size() < 3)
      fail("a face" + where() + " has " + std::to_string(corners_.size()) +
           " corners; a face needs 3 or more");
    if (corners_.size() > kMaxPolygonCorners)
      fail("a face" + where() + " has " + std::to_string(corners_.size()) +
           " corners, more than the " + std::to_string(kMaxPolygonCorners) +
           " this reader triangulates");
    groups_.face(faces_.size());
    const auto n = static_cast<std::uint32_t>(corners_.size());
    // Quads and larger polygons are laid out as fans from corner 0 for now, which names the
    // corners in their order (the order the vertices are numbered in); they are split for good
    // once every vertex is known (a face may name vertices defined after it).
    if (n == 4) quads_.push_back(faces_.size());
    if (n > 4) polygons_.push_back({faces_.size(), polygon_corners_.size()});
    if (n > 4) polygon_corners_.insert(polygon_corners_.end(), corners_.begin(), corners_.end());
    for (std::uint32_t k = 1; k + 1 < n; ++k)
      faces_.push_back({corners_[0], corners_[k], corners_[k + 1]});
  }

  /// The vertex of a corner "v", "v/vt", "v//vn" or "v/vt/vn", 0-based. A positive index may
  /// name a vertex defined further on: it is checked at the end.
  std::uint32_t corner(std::string_view word) {
    const std::size_t slash = word.find('/');
    const std::string_view index_text = word.substr(0, slash);
    long long index = 0;
    bool valid = whole_number(index_text, index);
    if (valid && slash != std::string_view::npos) {  // texture and normal indices, not used
      const std::string_view rest = word.substr(slash + 1);
      const std::size_t second = rest.find('/');
      long long unused = 0;
      for (const std::string_view part :
           {rest.substr(0, second),
            second == std::string_view::npos ? std::string_view() : rest.substr(second + 1)})
        valid = valid && (part.empty() || whole_number(part, unused));
      valid = valid && (second == std::string_view::npos ||
                        rest.substr(second + 1).find('/') == std::string_view::npos);
    }
    if (!valid)
      fail("a face" + where() + " names '" + printable(std::string(word), 40) +
           "', which is not a vertex index");
    const auto so_far = static_cast<long long>(positions_.size());
    if (index == 0 || (index < 0 && index < -so_far))  // not -index: LLONG_MIN
      fail("a face" + where() + " names vertex " + std::to_string(index) + ", but " +
           (index < 0 ? std::to_string(so_far) + " vertices precede it"
                      : "the file has " + std::to_string(so_far) + " vertices") +
           " (indices count from 1)");
    if (index < 0) return static_cast<std::uint32_t>(so_far + index);
    if (index > largest_index_) {
      largest_index_ = index;
      largest_index_line_ = lines_.line_number();
    }
    return index > UINT32_MAX ? UINT32_MAX : static_cast<std::uint32_t>(index - 1);
  }

  RawMesh finish() {
    if (faces_.empty()) fail("the mesh is empty (no triangles)");
    if (largest_index_ > static_cast<long long>(positions_.size()))
      fail("a face (line " + std::to_string(largest_index_line_) + ") names vertex " +
           std::to_string(largest_index_) + ", but the file has " +
           std::to_string(positions_.size()) + " vertices (indices count from 1)");
    RawMesh mesh;
    mesh.skipped_primitives = skipped_primitives_;
    const auto order = groups_.scene_order(faces_.size());
    number_vertices(mesh, order);
    split_polygons(mesh.vertices);
    mesh.faces = in_scene_order(order);
    return mesh;
  }

  /// Numbers the vertices in the order the faces (in scene order) first name them.
  void number_vertices(RawMesh& mesh,
                       const std::vector<std::pair<std::size_t, std::size_t>>& order) {
    std::vector<std::uint32_t> number(positions_.size(), UINT32_MAX);
    mesh.vertices.reserve(positions_.size());
    const auto visit = [&](std::size_t first, std::size_t last) {
      for (std::size_t f = first; f < last; ++f)
        for (std::uint32_t& index : faces_[f]) {
          if (number[index] == UINT32_MAX) {
            number[index] = static_cast<std::uint32_t>(mesh.vertices.size());
            const Float3& p = positions_[index];
            mesh.vertices.emplace_back(p[0], p[1], p[2]);
          }
          index = number[index];
        }
    };
    if (order.empty())
      visit(0, faces_.size());
    else
      for (const auto& [first, last] : order) visit(first, last);
    for (std::uint32_t& index : polygon_corners_) index = number[index];
    mesh.unreferenced_vertices = positions_.size() - mesh.vertices.size();
    mesh.vertices.shrink_to_fit();
    positions_ = {};
  }

  /// Splits the quads and larger polygons as aiProcess_Triangulate would (see the file's top).
  void split_polygons(const std::vector<Eigen::Vector3d>& vertices) {
    const auto point = [&](std::uint32_t v) {
      return Float3{static_cast<float>(vertices[v].x()), static_cast<float>(vertices[v].y()),
                    static_cast<float>(vertices[v].z())};
    };
    for (const std::size_t f : quads_) {
      const std::array<std::uint32_t, 4> q{faces_[f][0], faces_[f][1], faces_[f][2],
                                           faces_[f + 1][2]};
      const int s = quad_start({point(q[0]), point(q[1]), point(q[2]), point(q[3])});
      faces_[f] = {q[s], q[(s + 1) % 4], q[(s + 2) % 4]};
      faces_[f + 1] = {q[s], q[(s + 2) % 4], q[(s + 3) % 4]};
    }
    for (std::size_t k = 0; k < polygons_.size(); ++k) {
      const std::size_t begin = polygons_[k].corners;
      const std::size_t end =
          k + 1 < polygons_.size() ? polygons_[k + 1].corners : polygon_corners_.size();
      corners_.assign(polygon_corners_.begin() + static_cast<std::ptrdiff_t>(begin),
                      polygon_corners_.begin() + static_cast<std::ptrdiff_t>(end));
      clip_ears(corners_, vertices, faces_.data() + polygons_[k].first_face);
    }
  }

  std::vector<Face> in_scene_order(const std::vector<std::pair<std::size_t, std::size_t>>& order) {
    if (order.empty()) return std::move(faces_);
    std::vector<Face> faces;
    faces.reserve(faces_.size());
    for (const auto& [first, last] : order)
      faces.insert(faces.end(), faces_.begin() + static_cast<std::ptrdiff_t>(first),
                   faces_.begin() + static_cast<std::ptrdiff_t>(last));
    return faces;
  }

  struct Polygon {
    std::size_t first_face;
    std::size_t corners;  ///< offset into polygon_corners_
  };

  const std::string& path_;
  LineSource lines_;
  std::vector<Float3> positions_;  ///< the file's vertices, in float as Assimp read them
  std::vector<Face> faces_;        ///< file vertex indices until number_vertices
  std::vector<std::uint32_t> corners_;
  std::vector<std::size_t> quads_;  ///< first triangle of each quad
  std::vector<Polygon> polygons_;
  std::vector<std::uint32_t> polygon_corners_;
  MeshGroups groups_;
  std::size_t skipped_primitives_ = 0;
  std::size_t coloured_line_ = 0, plain_line_ = 0;
  long long largest_index_ = 0;
  std::size_t largest_index_line_ = 0;
};

}  // namespace

RawMesh read_obj(const std::string& path) {
  return ObjReader(path).read();
}

}  // namespace graspmap::detail
