#include "qhull_hull.hpp"

#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <string>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "graspmap/core/error.hpp"

namespace graspmap::detail {
namespace {

static_assert(sizeof(Wrench) == 6 * sizeof(coordT), "wrenches must be packed 6-vectors");

// Qhull reports errors by longjmp to qh->errexit. qh_new_qhull sets that point itself; every later
// call that may fail (here qh_getarea) needs its own. The setjmp frame holds no C++ object with a
// destructor, so a longjmp out of Qhull skips nothing.
int compute_area_volume(qhT* qh) {
  const int exitcode = setjmp(qh->errexit);
  if (exitcode == 0) {
    qh->NOerrexit = False;
    qh_getarea(qh, qh->facet_list);
  }
  qh->NOerrexit = True;
  return exitcode;
}

// Captures everything Qhull prints (it writes to FILE*s) so nothing reaches stdout or stderr.
class MessageStream {
 public:
  MessageStream() : file_(open_memstream(&buffer_, &size_)) {
    if (file_ == nullptr) throw Error("qhull: cannot open a message stream");
  }
  ~MessageStream() {
    if (file_ != nullptr) std::fclose(file_);
    std::free(buffer_);
  }
  MessageStream(const MessageStream&) = delete;
  MessageStream& operator=(const MessageStream&) = delete;
  FILE* file() { return file_; }
  std::string text() {
    std::fflush(file_);
    std::string s = buffer_ != nullptr ? std::string(buffer_, size_) : std::string();
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    const auto newline = s.find('\n');
    return newline == std::string::npos ? s : s.substr(0, newline);
  }

 private:
  char* buffer_ = nullptr;
  std::size_t size_ = 0;
  FILE* file_ = nullptr;
};

// Frees a qhT's memory whatever happens.
class QhullSession {
 public:
  explicit QhullSession(FILE* messages) { qh_zero(&qh_, messages); }
  ~QhullSession() {
    qh_freeqhull(&qh_, !qh_ALL);
    int curlong = 0, totlong = 0;
    qh_memfreeshort(&qh_, &curlong, &totlong);
  }
  QhullSession(const QhullSession&) = delete;
  QhullSession& operator=(const QhullSession&) = delete;
  qhT* get() { return &qh_; }

 private:
  qhT qh_;
};

}  // namespace

namespace {

// One attempt with the given options; false (and the message) when Qhull gives up.
bool try_qhull_hull(std::span<const Wrench> points, const HullRequest& request,
                    const char* qhull_options, Hull& hull, std::string& message) {
  MessageStream messages;
  QhullSession session(messages.file());
  qhT* qh = session.get();
  char options[64];
  std::snprintf(options, sizeof options, "%s", qhull_options);
  auto* coordinates = const_cast<coordT*>(points.data()->data());
  const int exitcode = qh_new_qhull(qh, 6, static_cast<int>(points.size()), coordinates, False,
                                    options, messages.file(), messages.file());
  if (exitcode != 0) {
    message = "exit code " + std::to_string(exitcode) + ": " + messages.text();
    return false;
  }
  hull = Hull{};
  if (request.volume) {
    if (compute_area_volume(qh) != 0) {
      message = "computing the volume: " + messages.text();
      return false;
    }
    hull.volume = qh->totvol;
  }
  facetT* facet;
  if (request.facets) {
    hull.facets.reserve(static_cast<std::size_t>(qh->num_facets));
    FORALLfacets {
      HullFacet f;
      for (int k = 0; k < 6; ++k) f.normal[k] = facet->normal[k];
      f.offset = facet->offset;
      hull.facets.push_back(f);
    }
  }
  if (request.vertices) {
    vertexT* vertex;
    hull.vertices.reserve(static_cast<std::size_t>(qh->num_vertices));
    FORALLvertices {
      hull.vertices.push_back(qh_pointid(qh, vertex->point));
    }
  }
  return true;
}

}  // namespace

Hull qhull_hull(std::span<const Wrench> points, const HullRequest& request) {
  // Qhull's defaults (merged facets, exact pre-merges 'Qx' in 6-D) are robust on the coplanar
  // wrenches of flat faces, where 'Q0' fails. Very thin sets (pyramids with mu ~ 1e-8) can end in
  // a "wide merge due to dupridge" topology error; Qhull's advice is 'Q12', which allows it, then
  // 'Q14' (merge pinched vertices). No 'QJ' (joggle moves epsilon) and no 'Qt'
  // (twice as slow; merged facets have the same planes). 'Pp': no precision warnings.
  static constexpr const char* kAttempts[] = {"qhull Pp", "qhull Q12 Pp", "qhull Q12 Q14 Pp"};
  Hull hull;
  std::string message;
  for (const char* options : kAttempts)
    if (try_qhull_hull(points, request, options, hull, message)) return hull;
  throw Error("qhull failed (" + message + ")");
}

}  // namespace graspmap::detail
