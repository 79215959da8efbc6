// cellwatch._cellwatch: the engine, scenarios and their simulation for Python (pybind11). The
// report's keys come from the engine's own JSON line (engine/report_json.h); geometry comes as
// numpy arrays. ConfigError surfaces as cellwatch.ConfigError (a ValueError), same message.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/engine.h"
#include "engine/report_json.h"
#include "engine/scenario.h"
#include "engine/simulated_input.h"
#include "robot/model_library.h"
#include "robot/simulated_robot.h"
#include "sensors/cell_simulation.h"
#include "sensors/config_error.h"

namespace py = pybind11;

namespace cellwatch {

namespace {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");

using FloatArray = py::array_t<float, py::array::c_style>;
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A loaded scenario; engines and simulations made from it share it (the simulated robot refers
// to its robot configuration).
struct PyScenario {
  std::string path;
  Scenario sc;
};

// A polytope as (vertices (n, 3) float64, faces (m, 3) int32): the triangles of the report's dump.
py::tuple mesh(const ConvexPolytope& p, std::vector<std::array<int, 3>>& triangles) {
  const std::span<const Vec3> v = p.vertices();
  py::array_t<double> vertices({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}});
  if (!v.empty()) std::memcpy(vertices.mutable_data(), v.data(), v.size() * sizeof(Vec3));
  p.triangulate(triangles);
  py::array_t<std::int32_t> faces({static_cast<py::ssize_t>(triangles.size()), py::ssize_t{3}});
  if (!triangles.empty()) std::memcpy(faces.mutable_data(), triangles.data(), triangles.size() * sizeof(triangles[0]));
  return py::make_tuple(std::move(vertices), std::move(faces));
}

// A depth image as a float32 numpy array without a copy when it already is one (C order);
// otherwise converted (a copy). `keep` holds the array for the cycle.
std::span<const float> depth_view(const py::handle& frame, int sensor, std::vector<py::object>& keep) {
  py::array a;
  if (py::isinstance<FloatArray>(frame)) {
    a = py::reinterpret_borrow<py::array>(frame);
  } else {
    auto converted = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(frame);
    if (!converted) {
      PyErr_Clear();
      throw py::type_error("frames[" + std::to_string(sensor) + "]: expected a depth image (array of float32), got " +
                           std::string(py::str(py::type::of(frame))));
    }
    a = std::move(converted);
  }
  keep.push_back(a);
  return {static_cast<const float*>(a.data()), static_cast<size_t>(a.size())};
}

std::span<const double> joints_view(const py::handle& values, const char* what, std::vector<py::object>& keep) {
  if (values.is_none()) return {};
  DoubleArray a = DoubleArray::ensure(values);
  if (!a) {
    PyErr_Clear();
    throw py::type_error(std::string(what) + ": expected an array of numbers");
  }
  keep.push_back(a);
  return {a.data(), static_cast<size_t>(a.size())};
}

class PyEngine {
 public:
  PyEngine(std::shared_ptr<PyScenario> scenario, int threads, bool dump)
      : engine_(make_engine(scenario->sc, scenario->path, threads, dump)),
        report_type_(py::module_::import("cellwatch.report").attr("Report")),
        loads_(py::module_::import("json").attr("loads")) {
    frames_.resize(engine_->sensors().size());
  }

  // One cycle: frames[i] is sensor i's depth image (None: missing), stamped `timestamps[i]` (default
  // `time`); q_now and lookahead (K x dof, or flat) in radians / metres.
  py::object process(double time, const py::sequence& frames, const py::object& q_now, const py::object& lookahead,
                     const py::object& timestamps) {
    keep_.clear();
    const size_t n = py::len(frames);
    frames_.assign(n, SensorFrame{});
    std::vector<double> stamps;
    if (!timestamps.is_none()) stamps = timestamps.cast<std::vector<double>>();
    if (!stamps.empty() && stamps.size() != n)
      throw py::value_error("timestamps: expected " + std::to_string(n) + " values, got " + std::to_string(stamps.size()));
    for (size_t i = 0; i < n; ++i) {
      const py::handle f = frames[i];
      frames_[i].timestamp = stamps.empty() ? time : stamps[i];
      if (!f.is_none()) frames_[i].depth = depth_view(f, static_cast<int>(i), keep_);
    }
    CycleInput in{time, frames_, joints_view(q_now, "q_now", keep_), joints_view(lookahead, "lookahead", keep_)};
    const CycleReport* r = nullptr;
    {
      py::gil_scoped_release unlocked;
      r = &engine_->process(in);
    }
    keep_.clear();
    return report(*r);
  }

  const Engine& engine() const { return *engine_; }

 private:
  py::object report(const CycleReport& r) {
    py::list fused, known, zones;
    for (size_t k = 0; k < r.fused_objects.size(); ++k) {
      const FusedObject& o = r.fused_objects[k];
      py::dict d;
      d["mesh"] = mesh(o.polytope, triangles_);
      d["tuple"] = o.tuple;
      d["cover"] = o.cover;
      d["group"] = o.group;
      d["robot_piece"] = k < r.robot_piece.size() && r.robot_piece[k];
      fused.append(std::move(d));
    }
    for (const FusedObject& o : r.known_volumes) known.append(mesh(o.polytope, triangles_));
    for (const ConvexPolytope& z : r.safety_zones) zones.append(mesh(z, triangles_));
    return report_type_(loads_(to_json_line(r, false)), fused, known, zones);
  }

  std::unique_ptr<Engine> engine_;
  py::object report_type_, loads_;
  std::vector<SensorFrame> frames_;
  std::vector<py::object> keep_;
  std::vector<std::array<int, 3>> triangles_;
};

// A scenario's cell in simulation with its robot on its trajectory: depth frames as numpy arrays,
// with the scenario's injected faults (a dropped frame is None, the reported joint state is wrong)
// as `cellwatch run` feeds them to the engine (engine/simulated_input.h).
class PySimulation {
 public:
  explicit PySimulation(std::shared_ptr<PyScenario> scenario)
      : scenario_(std::move(scenario)),
        sim_(scenario_->sc.cell),
        robot_(scenario_->sc.robot ? std::optional<SimulatedRobot>(std::in_place, sim_, *scenario_->sc.robot)
                                   : std::nullopt),
        input_(scenario_->sc, sim_, robot_ ? &*robot_ : nullptr) {}

  // Frame k: (time, [depth (h, w) float32 per sensor], [ids (h, w) int32 per sensor]); None for a
  // sensor whose frame the scenario's faults drop.
  py::tuple render(int frame, bool noise) {
    const CycleInput& in = input_.frame(frame, noise);
    py::list depth, ids;
    for (size_t i = 0; i < input_.depth().size(); ++i) {
      depth.append(image(input_.depth()[i]));
      ids.append(image(input_.ids()[i]));
    }
    return py::make_tuple(in.time, depth, ids);
  }

  // Frame k as Engine.process's arguments: (time, frames, q_now, lookahead (K, dof)); q_now is the
  // joint state the robot reports (the scenario's joint faults included).
  py::tuple cycle(int frame, bool noise) {
    const py::tuple rendered = render(frame, noise);
    const CycleInput& in = input_.input();
    if (!robot_) return py::make_tuple(in.time, rendered[1], py::none(), py::none());
    const py::ssize_t dof = static_cast<py::ssize_t>(in.q_now.size());
    const py::ssize_t k = dof > 0 ? static_cast<py::ssize_t>(in.lookahead.size()) / dof : 0;
    py::array_t<double> la({k, dof});
    if (!in.lookahead.empty()) std::memcpy(la.mutable_data(), in.lookahead.data(), in.lookahead.size() * sizeof(double));
    return py::make_tuple(in.time, rendered[1], py::array_t<double>(dof, in.q_now.data()), la);
  }

 private:
  template <class T>
  static py::object image(const Image<T>& im) {
    if (im.pixels.empty()) return py::none();  // a dropped frame
    py::array_t<T> a({static_cast<py::ssize_t>(im.height), static_cast<py::ssize_t>(im.width)});
    std::memcpy(a.mutable_data(), im.pixels.data(), im.pixels.size() * sizeof(T));
    return a;
  }

  std::shared_ptr<PyScenario> scenario_;
  CellSimulation sim_;
  std::optional<SimulatedRobot> robot_;
  SimulatedInput input_;
};

py::dict sensor_info(const Sensor& s) {
  py::dict d;
  d["name"] = s.name();
  d["width"] = s.width();
  d["height"] = s.height();
  d["min_range"] = s.min_range();
  d["max_range"] = s.max_range();
  const Vec3 o = s.origin_W();
  d["origin"] = py::make_tuple(o.x, o.y, o.z);  // world frame, metres
  return d;
}

py::list sensor_list(std::span<const Sensor> sensors) {
  py::list out;
  for (const Sensor& s : sensors) out.append(sensor_info(s));
  return out;
}

}  // namespace

}  // namespace cellwatch

PYBIND11_MODULE(_cellwatch, m) {
  using namespace cellwatch;
  m.doc() = "cellwatch: collision detection for unknown objects from multiple depth images";
  py::register_exception<ConfigError>(m, "ConfigError", PyExc_ValueError);

  m.def("data_directory", &data_directory, "The directory holding robots/ (see README, Install)");

  py::class_<PyScenario, std::shared_ptr<PyScenario>>(m, "Scenario", "A loaded scenario file")
      .def_readonly("path", &PyScenario::path)
      .def_property_readonly("sensors", [](const PyScenario& s) { return sensor_list(s.sc.cell.sensors); })
      .def_property_readonly("frames", [](const PyScenario& s) { return s.sc.cell.run.frames; })
      .def_property_readonly("clip_box",
                             [](const PyScenario& s) {
                               const Aabb& b = s.sc.cell.clip_box;
                               return py::make_tuple(py::make_tuple(b.min.x, b.min.y, b.min.z),
                                                     py::make_tuple(b.max.x, b.max.y, b.max.z));
                             })
      .def_property_readonly("rate_hz", [](const PyScenario& s) { return s.sc.cell.run.rate_hz; })
      .def("frame_time", [](const PyScenario& s, int k) { return s.sc.cell.run.frame_time(k); })
      .def_property_readonly("robot_dof",
                             [](const PyScenario& s) { return s.sc.robot ? s.sc.robot->model->dof() : 0; });
  m.def(
      "load_scenario",
      [](const std::string& path) {
        return std::make_shared<PyScenario>(PyScenario{path, load_scenario(path)});
      },
      py::arg("path"), "Load a scenario YAML file; raises ConfigError naming the file, key and value");

  py::class_<PyEngine>(m, "Engine", "One surveillance cycle per process() call")
      .def(py::init<std::shared_ptr<PyScenario>, int, bool>(), py::arg("scenario"), py::arg("threads") = -1,
           py::arg("dump") = false)
      .def("process", &PyEngine::process, py::arg("time"), py::arg("frames"), py::arg("q_now") = py::none(),
           py::arg("lookahead") = py::none(), py::arg("timestamps") = py::none())
      .def_property_readonly("sensors", [](const PyEngine& e) { return sensor_list(e.engine().sensors()); })
      .def_property_readonly("surveilled_space", [](const PyEngine& e) {
        std::vector<std::array<int, 3>> triangles;
        return mesh(e.engine().surveilled_space(), triangles);
      });

  py::class_<PySimulation>(m, "Simulation", "A scenario's cell simulated frame by frame")
      .def(py::init<std::shared_ptr<PyScenario>>(), py::arg("scenario"))
      .def("render", &PySimulation::render, py::arg("frame"), py::arg("noise") = true)
      .def("cycle", &PySimulation::cycle, py::arg("frame"), py::arg("noise") = true);
}
