#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "graspmap/bench/sampler_benchmark.hpp"
#include "graspmap/core/error.hpp"

namespace graspmap {
namespace {

TEST(ObjectSpec, UnitsOrAFactorAfterTheColon) {
  EXPECT_EQ(parse_object_spec("mug").name_or_path, "mug");
  EXPECT_EQ(parse_object_spec("mug").scale, 1.0);
  const ObjectSpec cm = parse_object_spec("dir/scan.obj:cm");
  EXPECT_EQ(cm.name_or_path, "dir/scan.obj");
  EXPECT_EQ(cm.scale, 0.01);
  EXPECT_EQ(parse_object_spec("part.stl:mm").scale, 0.001);
  EXPECT_EQ(parse_object_spec("part.stl:m").scale, 1.0);
  const ObjectSpec bunny = parse_object_spec("bunny.obj:0.07");
  EXPECT_EQ(bunny.name_or_path, "bunny.obj");
  EXPECT_EQ(bunny.scale, 0.07);
  EXPECT_EQ(parse_object_spec("a:b:1e-3").name_or_path, "a:b");  // the last colon
  EXPECT_EQ(parse_object_spec("a:b:1e-3").scale, 0.001);
}

TEST(ObjectSpec, BadSuffixesAreRefusedWithTheSpecNamed) {
  for (const char* spec : {"scan.obj:inch", "scan.obj:", "scan.obj:0", "scan.obj:-0.01",
                           "scan.obj:nan", "scan.obj:inf", "scan.obj:1e10", "scan.obj:0.07x"}) {
    SCOPED_TRACE(spec);
    try {
      parse_object_spec(spec);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find(spec), std::string::npos) << error.what();
    }
  }
}

// numpy's default (linear between order statistics): for 1, 2, 3, 4 the positions 0.75, 1.5
// and 2.25 give 1.75, 2.5 and 3.25; the order of the grasps does not matter.
TEST(QualityQuartiles, LinearBetweenOrderStatisticsByHand) {
  std::vector<Grasp> grasps(4);
  const double values[] = {3.0, 1.0, 4.0, 2.0};
  for (std::size_t i = 0; i < grasps.size(); ++i) grasps[i].quality = values[i];
  const QualityQuartiles q = quality_quartiles(grasps);
  EXPECT_DOUBLE_EQ(q.q25, 1.75);
  EXPECT_DOUBLE_EQ(q.median, 2.5);
  EXPECT_DOUBLE_EQ(q.q75, 3.25);
  grasps.resize(1);
  const QualityQuartiles one = quality_quartiles(grasps);
  EXPECT_EQ(one.q25, 3.0);
  EXPECT_EQ(one.q75, 3.0);
  EXPECT_EQ(quality_quartiles({}).median, 0.0);
}

}  // namespace
}  // namespace graspmap
