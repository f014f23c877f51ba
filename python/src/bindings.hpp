#pragma once

// Shared pieces of the Python module's translation units: numpy views and copies, keyword
// options, and running a long library call so that Ctrl-C and progress callbacks work.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "graspmap/grasp_map/grasp_map_sampler.hpp"
#include "graspmap/hand/hand_model.hpp"
#include "graspmap/kinematics/arm_model.hpp"
#include "graspmap/planner/standard_planner.hpp"

namespace graspmap::python {

namespace py = pybind11;

// One function per translation unit adds its classes and functions to the module.
void bind_mesh(py::module_& m);
void bind_quality(py::module_& m);
void bind_planner(py::module_& m);
void bind_hand_arm(py::module_& m);
void bind_maps(py::module_& m);

class Options;

/// The planner set-up of the keyword options every planner call shares (Planner, GraspMap.build),
/// with the command's defaults for the contact sampling and the finger-finger check.
PlannerSetup planner_setup(Options& options, ContactSampling sampling, bool self_collision);
/// The grasp-map sampler's keyword options (Planner's map=, GraspMap.probabilities) and which of
/// them were given (they override a map's tuned parameters, as the CLI's options do).
GraspMapSamplerChoice grasp_map_sampler_choice(Options& options);
/// A Hand, or the name or descriptor path HandModel::load_named takes.
std::shared_ptr<const HandModel> hand_from_python(const py::handle& hand);
/// "default" (the shipped iiwa 14; base and tip empty or its own links) or a URDF file with its
/// chain's base and tip links; ValueError otherwise.
ArmModel load_arm(const std::string& arm, const std::string& base, const std::string& tip);

/// A read-only numpy array over memory the library owns (no copy): `owner` (the Python object
/// holding that memory) is kept alive by the array.
template <class T>
py::array readonly_view(const T* data, std::vector<py::ssize_t> shape,
                        std::vector<py::ssize_t> strides, py::handle owner) {
  py::array view(py::dtype::of<T>(), std::move(shape), std::move(strides), data, owner);
  py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return view;
}

/// A new numpy array of `shape` holding a copy of `values` (row-major).
template <class T>
py::array_t<T> copy_array(const T* values, std::vector<py::ssize_t> shape) {
  py::array_t<T> out(shape);
  std::copy(values, values + out.size(), out.mutable_data());
  return out;
}

/// n x 3 array of a vector of 3-vectors (a copy).
py::array_t<double> vectors_array(const std::vector<Eigen::Vector3d>& vectors);
/// 4 x 4 homogeneous matrix of a pose.
py::array_t<double> matrix_array(const Eigen::Isometry3d& pose);
/// A pose given as [x, y, z, qx, qy, qz, qw] or as a 4 x 4 homogeneous matrix; ValueError naming
/// `what` otherwise.
Eigen::Isometry3d pose_from_python(const py::handle& value, const std::string& what);

/// A JSON value as the Python object json.loads would give.
py::object json_to_python(const nlohmann::json& value);

/// Keyword options of a call (Planner(**options), GraspMap.build): each taken once by name,
/// checked, and anything left over refused, as Python refuses an unknown keyword.
class Options {
 public:
  Options(py::kwargs kwargs, std::string call)
      : kwargs_(std::move(kwargs)), call_(std::move(call)) {}
  bool has(const char* name) const { return kwargs_.contains(name); }
  /// A finite float in [low, high], or `fallback` when not given (ValueError otherwise).
  double real(const char* name, double fallback, double low, double high);
  /// An int in [low, high], or `fallback`.
  long long integer(const char* name, long long fallback, long long low, long long high);
  bool flag(const char* name, bool fallback);
  std::string text(const char* name, const std::string& fallback);
  /// The raw value (None when not given) for options with their own conversion.
  py::object object(const char* name);
  /// TypeError for a keyword no take call asked for.
  void finish() const;

 private:
  py::object take(const char* name);
  py::kwargs kwargs_;
  std::string call_;
};

/// Runs `work` (a long library call) on a thread of its own with the GIL released, while the
/// calling thread waits. Python runs signal handlers on the main thread only, and only between
/// bytecodes, so the waiting thread takes the GIL briefly every 50 ms to run them
/// (PyErr_CheckSignals: Ctrl-C raises KeyboardInterrupt there) and to call `poll` (progress
/// callbacks, so they run on the caller's thread with the GIL held). When either raises, `stop`
/// is set (the work polls it, e.g. PlannerOptions::stop_requested, and ends with Cancelled), the
/// work is awaited and the Python exception re-raised. Library exceptions of `work` propagate
/// (translated by the module's exception translator).
void run_interruptible(const std::function<void()>& work, std::atomic<bool>& stop,
                       const std::function<void()>& poll = {});

/// The stop flag and progress of one long library call: hands the library its hooks
/// (stop_requested, on_progress, called on the library's threads) and runs the call with
/// run_interruptible, reporting progress to the Python callable `progress(done, count)` on the
/// calling thread whenever it changed.
class LongCall {
 public:
  /// `progress`: None or a callable taking two ints (TypeError otherwise).
  explicit LongCall(py::object progress);
  std::function<bool()> stop_requested() {
    return [this] { return stop_.load(std::memory_order_relaxed); };
  }
  std::function<void(std::size_t, std::uint64_t)> on_progress() {
    return [this](std::size_t done, std::uint64_t count) {
      done_ = done;
      count_ = count;
    };
  }
  /// Fills in what the planner's options and the grasp-map build's share (PlannerOptions,
  /// GraspMapBuildOptions): the run's seed, threads and attempts, and this call's hooks.
  template <class LibraryOptions>
  void configure(LibraryOptions& options, std::uint64_t seed, int threads,
                 std::uint64_t max_attempts) {
    options.seed = seed;
    options.threads = threads;
    options.max_attempts = max_attempts;
    options.stop_requested = stop_requested();
    options.on_progress = on_progress();
  }
  void run(const std::function<void()>& work);

 private:
  py::object progress_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> done_{0};
  std::atomic<std::uint64_t> count_{0};
  std::uint64_t reported_done_ = ~std::uint64_t{0};
  std::uint64_t reported_count_ = ~std::uint64_t{0};
};

}  // namespace graspmap::python
