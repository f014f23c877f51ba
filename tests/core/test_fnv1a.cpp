#include "graspmap/core/fnv1a.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

namespace graspmap {
namespace {

// Grasp-map seals, capability-map content hashes, cache file names and model fingerprints are
// FNV-1a 64 values: these are the published test vectors, so a changed hash cannot slip in.
TEST(Fnv1a, KnownValues) {
  EXPECT_EQ(fnv1a(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a("foobar"), 0x85944171f73967e8ULL);
  EXPECT_EQ(Fnv1a().value(), 0xcbf29ce484222325ULL);
}

TEST(Fnv1a, IncrementalEqualsWhole) {
  Fnv1a hash;
  hash.bytes("foo", 3);
  hash.bytes("bar", 3);
  EXPECT_EQ(hash.value(), fnv1a("foobar"));
}

TEST(Fnv1a, TypedValuesHashTheirBytes) {
  const double x = 0.25;
  const std::uint64_t n = 42;
  Fnv1a typed, raw;
  typed.add(x);
  typed.add(n);
  typed.add(std::string_view("ab"));
  raw.bytes(&x, sizeof x);
  raw.bytes(&n, sizeof n);
  const std::uint64_t length = 2;
  raw.bytes(&length, sizeof length);
  raw.bytes("ab", 2);
  EXPECT_EQ(typed.value(), raw.value());

  Fnv1a plus, minus;
  plus.add(0.0);
  minus.add(-0.0);
  EXPECT_NE(plus.value(), minus.value());  // raw bytes: callers that want -0 == +0 normalise
}

TEST(Fnv1a, Hex16KeepsLeadingZeros) {
  EXPECT_EQ(hex16(0xcbf29ce484222325ULL), "cbf29ce484222325");
  EXPECT_EQ(hex16(0x1fULL), "000000000000001f");
}

}  // namespace
}  // namespace graspmap
