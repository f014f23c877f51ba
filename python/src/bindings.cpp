#include "bindings.hpp"

#include <chrono>
#include <cmath>
#include <exception>
#include <future>
#include <sstream>
#include <thread>

#include "graspmap/core/pose.hpp"

namespace graspmap::python {

py::array_t<double> vectors_array(const std::vector<Eigen::Vector3d>& vectors) {
  py::array_t<double> out({static_cast<py::ssize_t>(vectors.size()), py::ssize_t{3}});
  auto view = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < vectors.size(); ++i)
    for (int k = 0; k < 3; ++k) view(static_cast<py::ssize_t>(i), k) = vectors[i][k];
  return out;
}

py::array_t<double> matrix_array(const Eigen::Isometry3d& pose) {
  py::array_t<double> out({py::ssize_t{4}, py::ssize_t{4}});
  auto view = out.mutable_unchecked<2>();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) view(r, c) = pose.matrix()(r, c);
  return out;
}

Eigen::Isometry3d pose_from_python(const py::handle& value, const std::string& what) {
  const auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!array) throw py::value_error(what + " must be [x, y, z, qx, qy, qz, qw] or a 4 x 4 matrix");
  const double* data = array.data();
  if (array.ndim() == 1 && array.shape(0) == 7) {
    try {
      return pose_from_xyz_quat(std::vector<double>(data, data + 7));
    } catch (const std::exception& e) {
      throw py::value_error(what + ": " + e.what());
    }
  }
  if (array.ndim() == 2 && array.shape(0) == 4 && array.shape(1) == 4) {
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m(r, c) = data[4 * r + c];
    const Eigen::Matrix3d rotation = m.topLeftCorner<3, 3>();
    // A rotation within rounding (a pose computed in float32 or printed with few digits).
    if (!m.allFinite() || !(rotation.transpose() * rotation).isIdentity(1e-6) ||
        !(rotation.determinant() > 0.0) || !m.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1)))
      throw py::value_error(what + " is not a rigid transform (rotation and translation)");
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = Eigen::Quaterniond(rotation).normalized().toRotationMatrix();
    pose.translation() = m.topRightCorner<3, 1>();
    return pose;
  }
  throw py::value_error(what + " must be [x, y, z, qx, qy, qz, qw] or a 4 x 4 matrix");
}

py::object json_to_python(const nlohmann::json& value) {
  return py::module_::import("json").attr("loads")(value.dump());
}

py::object Options::take(const char* name) {
  if (!kwargs_.contains(name)) return py::none();
  py::object value = kwargs_[name];
  PyDict_DelItemString(kwargs_.ptr(), name);
  return value;
}

double Options::real(const char* name, double fallback, double low, double high) {
  const py::object value = take(name);
  if (value.is_none()) return fallback;
  double x = 0.0;
  try {
    x = value.cast<double>();
  } catch (const py::cast_error&) {
    throw py::type_error(std::string(name) + " must be a number");
  }
  if (!std::isfinite(x) || x < low || x > high) {
    std::ostringstream message;
    message << name << " must be a finite number in [" << low << ", " << high << "], not " << x;
    throw py::value_error(message.str());
  }
  return x;
}

long long Options::integer(const char* name, long long fallback, long long low, long long high) {
  const py::object value = take(name);
  if (value.is_none()) return fallback;
  if (!py::isinstance<py::int_>(value) || py::isinstance<py::bool_>(value))
    throw py::type_error(std::string(name) + " must be an int");
  const long long x = value.cast<long long>();
  if (x < low || x > high)
    throw py::value_error(std::string(name) + " must be in [" + std::to_string(low) + ", " +
                          std::to_string(high) + "], not " + std::to_string(x));
  return x;
}

bool Options::flag(const char* name, bool fallback) {
  const py::object value = take(name);
  if (value.is_none()) return fallback;
  if (!py::isinstance<py::bool_>(value))
    throw py::type_error(std::string(name) + " must be a bool");
  return value.cast<bool>();
}

std::string Options::text(const char* name, const std::string& fallback) {
  const py::object value = take(name);
  if (value.is_none()) return fallback;
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  // Paths (pathlib.Path) are welcome wherever a file is named.
  if (py::hasattr(value, "__fspath__"))
    return py::str(value.attr("__fspath__")()).cast<std::string>();
  throw py::type_error(std::string(name) + " must be a str");
}

py::object Options::object(const char* name) {
  return take(name);
}

void Options::finish() const {
  for (const auto& item : kwargs_)
    throw py::type_error(call_ + " got an unexpected keyword argument '" +
                         py::str(item.first).cast<std::string>() + "'");
}

void run_interruptible(const std::function<void()>& work, std::atomic<bool>& stop,
                       const std::function<void()>& poll) {
  std::packaged_task<void()> task(work);
  std::future<void> done = task.get_future();
  std::optional<py::error_already_set> raised;
  {
    py::gil_scoped_release release;
    std::thread thread(std::move(task));
    while (done.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      py::gil_scoped_acquire acquire;
      try {
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        if (poll) poll();
      } catch (py::error_already_set& e) {
        raised = std::move(e);
        stop = true;
        break;
      }
    }
    thread.join();
  }
  if (raised) throw std::move(*raised);
  done.get();        // the library's exception, if any
  if (poll) poll();  // the final state
}

LongCall::LongCall(py::object progress) : progress_(std::move(progress)) {
  if (!progress_.is_none() && !PyCallable_Check(progress_.ptr()))
    throw py::type_error("progress must be callable: progress(done, count)");
}

void LongCall::run(const std::function<void()>& work) {
  run_interruptible(work, stop_, [this] {
    const std::uint64_t done = done_.load(), count = count_.load();
    if (progress_.is_none() || (done == reported_done_ && count == reported_count_)) return;
    reported_done_ = done;
    reported_count_ = count;
    progress_(done, count);
  });
}

}  // namespace graspmap::python
