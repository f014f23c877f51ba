// `graspmap quality` run as a real process: output format, backends, and bad input.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "graspmap/core/atomic_file.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

CliRun run_quality(const std::string& arguments) {
  const auto dir = test::temp_dir("cli");
  const std::string out = (dir / "out.txt").string(), err = (dir / "err.txt").string();
  const std::string command =
      std::string(GRASPMAP_CLI_PATH) + " quality " + arguments + " >" + out + " 2>" + err;
  const int status = std::system(command.c_str());
  CliRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = read_file(out);
  run.err = read_file(err);
  return run;
}

std::string write_contacts(const std::string& name, const std::string& text) {
  const auto path = test::temp_dir("contacts-" + name) / name;
  std::ofstream(path) << text;
  return path.string();
}

std::vector<nlohmann::json> lines(const std::string& text) {
  std::vector<nlohmann::json> result;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) result.push_back(nlohmann::json::parse(line));
  return result;
}

// Six contacts at the octahedron's vertices of the 4 cm built-in sphere, with normals, then the
// same points without normals (taken from the nearest faces), then two antipodal contacts.
const std::string kGrasps = R"({"grasps": [
  {"points": [[0.04,0,0],[-0.04,0,0],[0,0.04,0],[0,-0.04,0],[0,0,0.04],[0,0,-0.04]],
   "normals": [[1,0,0],[-1,0,0],[0,1,0],[0,-1,0],[0,0,1],[0,0,-1]]},
  {"points": [[0.04,0,0],[-0.04,0,0],[0,0.04,0],[0,-0.04,0],[0,0,0.04],[0,0,-0.04]]},
  {"points": [[0,0,0.04],[0,0,-0.04]], "normals": [[0,0,1],[0,0,-1]]}
]})";

TEST(QualityCli, PrintsOneLinePerGraspWithTheRequestedMetrics) {
  const std::string file = write_contacts("grasps.json", kGrasps);
  const CliRun fast = run_quality("--object sphere --contacts " + file +
                                  " --metrics epsilon,ows,volume --ows-samples 100");
  ASSERT_EQ(fast.exit_code, 0) << fast.err;
  const auto a = lines(fast.out);
  ASSERT_EQ(a.size(), 3u);
  for (const auto& line : a) {
    EXPECT_EQ(line.size(), 4u) << line;
    for (const char* key : {"force_closure", "epsilon", "ows", "volume"})
      EXPECT_TRUE(line.contains(key)) << line;
  }
  // The octahedron grasp is force closure; with 8 edges and mu = 0.5 its epsilon is 1/sqrt 6
  // for an exact sphere (about 0.408); the mesh's facets and centre shift it a little.
  EXPECT_TRUE(a[0]["force_closure"].get<bool>());
  EXPECT_NEAR(a[0]["epsilon"].get<double>(), 0.408, 0.02);
  EXPECT_TRUE(a[1]["force_closure"].get<bool>());
  EXPECT_NEAR(a[1]["epsilon"].get<double>(), a[0]["epsilon"].get<double>(), 0.02);
  EXPECT_FALSE(a[2]["force_closure"].get<bool>());
  EXPECT_EQ(a[2]["epsilon"].get<double>(), 0.0);

  const CliRun qhull =
      run_quality("--object sphere --contacts " + file +
                  " --metrics epsilon,ows,volume --ows-samples 100 --backend qhull");
  ASSERT_EQ(qhull.exit_code, 0) << qhull.err;
  const auto b = lines(qhull.out);
  ASSERT_EQ(b.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(a[i]["force_closure"], b[i]["force_closure"]);
    for (const char* key : {"epsilon", "ows", "volume"})
      EXPECT_NEAR(a[i][key].get<double>(), b[i][key].get<double>(),
                  1e-9 * (1.0 + std::abs(b[i][key].get<double>())))
          << key;
  }

  const CliRun only = run_quality("--object sphere --contacts " + file + " --metrics volume");
  ASSERT_EQ(only.exit_code, 0) << only.err;
  const auto c = lines(only.out);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].size(), 2u);
  EXPECT_TRUE(c[0].contains("volume"));
}

// The conventions: with --gws linf the measures are at least the L1 ones and with --ows normal
// the OWS measure is at least the cone one (test_conventions derives both); both backends agree
// under each, and force closure does not change. A regular tetrahedron's vertices on the sphere.
TEST(QualityCli, ConventionsChangeTheMeasuresNotForceClosure) {
  const double a = 0.04 / std::sqrt(3.0);
  const double v[4][3] = {{a, a, a}, {a, -a, -a}, {-a, a, -a}, {-a, -a, a}};
  std::ostringstream json;
  json << R"({"grasps": [{"points": [)";
  for (int i = 0; i < 4; ++i)
    json << (i ? "," : "") << "[" << v[i][0] << "," << v[i][1] << "," << v[i][2] << "]";
  json << "]}]}";
  const std::string file = write_contacts("tetrahedron.json", json.str());
  nlohmann::json result[2][2];
  for (int g = 0; g < 2; ++g)
    for (int o = 0; o < 2; ++o) {
      const std::string options = std::string(" --gws ") + (g ? "linf" : "l1") + " --ows " +
                                  (o ? "normal" : "cone") + " --ows-samples 100 --edges 4";
      const CliRun fast = run_quality("--object sphere --contacts " + file + options);
      const CliRun qhull =
          run_quality("--object sphere --contacts " + file + options + " --backend qhull");
      ASSERT_EQ(fast.exit_code, 0) << fast.err;
      ASSERT_EQ(qhull.exit_code, 0) << qhull.err;
      result[g][o] = lines(fast.out).at(0);
      const nlohmann::json reference = lines(qhull.out).at(0);
      EXPECT_TRUE(result[g][o]["force_closure"].get<bool>()) << options;
      for (const char* key : {"epsilon", "ows"})
        EXPECT_NEAR(result[g][o][key].get<double>(), reference[key].get<double>(),
                    1e-9 * reference[key].get<double>())
            << options << " " << key;
    }
  for (int o = 0; o < 2; ++o) {
    EXPECT_GT(result[1][o]["epsilon"].get<double>(), result[0][o]["epsilon"].get<double>());
    EXPECT_GT(result[1][o]["ows"].get<double>(), result[0][o]["ows"].get<double>());
  }
  for (int g = 0; g < 2; ++g) {
    EXPECT_EQ(result[g][1]["epsilon"], result[g][0]["epsilon"]);
    EXPECT_GE(result[g][1]["ows"].get<double>(), result[g][0]["ows"].get<double>());
  }
}

// Points are in the mesh file's units: the built-in sphere rewritten in centimetres, with the
// octahedron grasp in centimetres, gives the same result as in metres (epsilon is unitless:
// forces have unit normal part and torques are divided by rho).
TEST(QualityCli, ReadsPointsInTheMeshUnits) {
  const auto dir = test::temp_dir("units");
  const std::string metres = (dir / "sphere_m.obj").string(), cm = (dir / "sphere_cm.obj").string();
  ASSERT_EQ(std::system((std::string(GRASPMAP_CLI_PATH) + " object make sphere --out " + metres +
                         " 2>/dev/null")
                            .c_str()),
            0);
  std::istringstream in(read_file(metres));
  std::ofstream out(cm);
  out.precision(17);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("v ", 0) == 0) {
      std::istringstream v(line.substr(2));
      double x, y, z;
      v >> x >> y >> z;
      out << "v " << 100 * x << ' ' << 100 * y << ' ' << 100 * z << '\n';
    } else {
      out << line << '\n';
    }
  }
  out.close();
  const std::string in_cm = write_contacts("cm.json", R"({"grasps": [
    {"points": [[4,0,0],[-4,0,0],[0,4,0],[0,-4,0],[0,0,4],[0,0,-4]]}]})");
  const std::string in_m = write_contacts("m.json", R"({"grasps": [
    {"points": [[0.04,0,0],[-0.04,0,0],[0,0.04,0],[0,-0.04,0],[0,0,0.04],[0,0,-0.04]]}]})");
  const CliRun a =
      run_quality("--object " + cm + " --units cm --metrics epsilon --contacts " + in_cm);
  const CliRun b = run_quality("--object " + metres + " --metrics epsilon --contacts " + in_m);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  // Assimp reads coordinates as 32-bit floats, so the two files' vertices differ by ~1e-7
  // relative, and epsilon (through c, rho and the faces' normals) by a few 1e-6.
  EXPECT_NEAR(lines(a.out)[0]["epsilon"].get<double>(), lines(b.out)[0]["epsilon"].get<double>(),
              2e-5);
  // Metre coordinates read as centimetres are 100 times too small: far from the surface.
  const CliRun wrong = run_quality("--object " + cm + " --units cm --contacts " + in_m);
  EXPECT_EQ(wrong.exit_code, 1);
  EXPECT_NE(wrong.err.find("from the surface"), std::string::npos) << wrong.err;
}

struct BadCase {
  std::string name, contacts, options, message;
};

TEST(QualityCli, RejectsBadInputWithAClearError) {
  const std::string good = R"({"grasps": [{"points": [[0.04,0,0],[-0.04,0,0]]}]})";
  const std::vector<BadCase> cases = {
      {"malformed", R"({"grasps": [{"points": [[0.04,0,0]]})", "", "malformed JSON"},
      {"not_object", R"([1, 2, 3])", "", "expected an object"},
      {"mismatched", R"({"grasps": [{"points": [[0.04,0,0],[-0.04,0,0]], "normals": [[1,0,0]]}]})",
       "", "one normal per point"},
      {"far", R"({"grasps": [{"points": [[0.04,0,0],[0.5,0,0]]}]})", "", "from the surface"},
      {"nan_literal", R"({"grasps": [{"points": [[NaN,0,0]]}]})", "", "malformed JSON"},
      {"nan_string", R"({"grasps": [{"points": [["nan",0,0]]}]})", "", "3 numbers"},
      {"overflow", R"({"grasps": [{"points": [[1e999,0,0]]}]})", "", "malformed JSON"},
      {"zero_normal", R"({"grasps": [{"points": [[0.04,0,0]], "normals": [[0,0,0]]}]})", "",
       "zero length"},
      // Accepted before: the wrenches of a pad pulling the object (inward normal convention).
      {"inward_normal",
       R"({"grasps": [{"points": [[0.04,0,0],[-0.04,0,0]], "normals": [[1,0,0],[1,0,0]]}]})", "",
       "grasp 0, point 1: the normal points into the object ("},
      {"short_point", R"({"grasps": [{"points": [[0.04,0]]}]})", "", "3 numbers"},
      // Printed a quality line for a grasp of no contacts.
      {"no_points", R"({"grasps": [{"points": []}]})", "", "grasp 0: \"points\" is empty"},
      // nlohmann quotes the byte; the one-line error must stay printable.
      {"not_utf8", "{\"grasps\": [], \"x\": \"\xff\"}", "", "ill-formed UTF-8 byte"},
      {"negative_mu", good, "--mu -0.5", "friction coefficient"},
      {"nan_mu", good, "--mu nan", "friction coefficient"},
      {"few_edges", good, "--edges 2", "edges"},
      {"bad_metric", good, "--metrics epsilon,speed", "unknown metric"},
      {"bad_backend", good, "--backend gpu", "unknown backend"},
      {"bad_gws", good, "--gws l2", "--gws"},
      {"bad_ows", good, "--ows ball", "--ows"},
  };
  for (const BadCase& c : cases) {
    const std::string file = write_contacts(c.name + ".json", c.contacts);
    const CliRun run = run_quality("--object sphere --contacts " + file + " " + c.options);
    EXPECT_EQ(run.exit_code, 1) << c.name << ": " << run.err;
    EXPECT_NE(run.err.find("graspmap: error:"), std::string::npos) << c.name << ": " << run.err;
    EXPECT_NE(run.err.find(c.message), std::string::npos) << c.name << ": " << run.err;
    EXPECT_TRUE(run.out.empty()) << c.name << ": no partial output";
    for (const char ch : run.err) EXPECT_TRUE(ch == '\n' || (ch >= 0x20 && ch < 0x7F)) << c.name;
  }
  const CliRun missing = run_quality("--object sphere --contacts /nonexistent/grasps.json");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("/nonexistent/grasps.json"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace graspmap
