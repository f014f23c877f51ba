#include "graspmap/wrench/contact_sampling.hpp"

#include "graspmap/mesh/face_sampler.hpp"

namespace graspmap {

std::vector<Contact> random_contacts(const TriangleMesh& mesh, std::size_t count, Rng& rng) {
  std::vector<Contact> contacts;
  contacts.reserve(count);
  for (const SurfacePoint& s : sample_surface(mesh, count, rng))
    contacts.push_back({s.point, mesh.normal(s.face), s.face});
  return contacts;
}

}  // namespace graspmap
