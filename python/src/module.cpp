// The extension module graspmap._graspmap (imported by graspmap/__init__.py): a thin layer over
// the library. Library errors become the Python exceptions a user expects, with the CLI's
// one-line messages.
#include <filesystem>

#include "bindings.hpp"
#include "graspmap/core/cancelled.hpp"
#include "graspmap/core/data_dir.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/text.hpp"
#include "graspmap/core/version.hpp"

namespace {

void translate(std::exception_ptr error) {
  namespace gm = graspmap;
  const auto raise = [](PyObject* type, const char* what) {
    PyErr_SetString(type, gm::printable(what, 2000).c_str());
  };
  try {
    if (error) std::rethrow_exception(error);
  } catch (const gm::Cancelled& e) {
    raise(PyExc_KeyboardInterrupt, e.what());
  } catch (const gm::FileError& e) {
    std::error_code ec;
    const bool missing = !std::filesystem::exists(e.path(), ec) && !ec;
    raise(missing ? PyExc_FileNotFoundError : PyExc_OSError, e.what());
  } catch (const gm::InputError& e) {
    raise(PyExc_ValueError, e.what());
  } catch (const gm::Error& e) {
    raise(PyExc_RuntimeError, e.what());
  }
}

}  // namespace

PYBIND11_MODULE(_graspmap, m) {
  namespace py = pybind11;
  m.doc() = "graspmap: multi-fingered grasp planning with object-specific grasp maps";
  m.attr("__version__") = graspmap::version();
  py::register_exception_translator(&translate);
  m.def(
      "data_dir", [] { return graspmap::data_dir().string(); },
      "The folder of the shipped data (hands/, arms/): $GRASPMAP_DATA_DIR, else share/graspmap "
      "of the prefix the library is installed in, else the source tree's data/.");
  graspmap::python::bind_mesh(m);
  graspmap::python::bind_quality(m);
  graspmap::python::bind_hand_arm(m);
  graspmap::python::bind_planner(m);
  graspmap::python::bind_maps(m);
}
