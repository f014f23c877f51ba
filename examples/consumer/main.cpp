// Plans five grasps on the built-in mug with the shipped default hand, through an installed
// graspmap. Usage: graspmap_consumer [PREFIX]; with PREFIX, the shipped data must have been found
// under it (the installed copy, not a source tree). Exit status 0 on success.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <string>

#include "graspmap/core/data_dir.hpp"
#include "graspmap/core/version.hpp"
#include "graspmap/hand/hand_model.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/planner/grasp_planner.hpp"
#include "graspmap/planner/standard_planner.hpp"

int main(int argc, char** argv) {
  try {
    namespace fs = std::filesystem;
    const fs::path data = fs::weakly_canonical(graspmap::data_dir());
    std::printf("graspmap %s, data in %s\n", graspmap::version(), data.string().c_str());
    if (argc > 1) {
      const std::string prefix = fs::weakly_canonical(argv[1]).string() + "/";
      if (data.string().rfind(prefix, 0) != 0) {
        std::fprintf(stderr, "graspmap_consumer: the data folder is not under %s\n",
                     prefix.c_str());
        return 1;
      }
    }

    auto mesh =
        std::make_shared<const graspmap::TriangleMesh>(graspmap::make_builtin_object("mug"));
    auto hand = graspmap::HandModel::load_named("default");
    graspmap::PlannerSetup setup;
    setup.sampling = graspmap::ContactSampling::Hand;
    const graspmap::PlanningContext context = graspmap::PlanningContext::create(mesh, hand, setup);
    const graspmap::GraspPlanner planner(graspmap::standard_stages(context));
    graspmap::PlannerOptions options;
    options.count = 5;
    options.seed = 1;
    const graspmap::PlanResult result = planner.plan(options);
    for (const graspmap::Grasp& grasp : result.grasps)
      std::printf("grasp from attempt %llu: quality %.4f, robust quality %.4f\n",
                  static_cast<unsigned long long>(grasp.attempt), grasp.quality,
                  grasp.robust_quality);
    if (result.grasps.size() != options.count) {
      std::fprintf(stderr, "graspmap_consumer: %zu of %zu grasps found\n", result.grasps.size(),
                   options.count);
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "graspmap_consumer: error: %s\n", e.what());
    return 1;
  }
}
