// The objective of eq. 1 and the simulated-annealing tuner: walktune._native.ClipFit,
// prepare_clip_fit, WalkObjective, make_cycle_objective, CancelFlag and anneal.
//
// WalkObjective is callable on a numpy vector (a full evaluation with the GIL released), so Python
// optimisers (scipy, CMA-ES) can run on exactly the C++ objective the annealer uses.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "bindings.h"
#include "walktune/error.h"
#include "walktune/objective/clip_fit.h"
#include "walktune/procedure/params.h"
#include "walktune/tune/annealer.h"

namespace py = pybind11;

namespace walktune::python {
namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::vector<double> ToParams(const DoubleArray& x, const char* what) {
  if (x.ndim() != 1 || x.shape(0) != kParamCount)
    throw py::value_error(std::string(what) + " must be a vector of " + std::to_string(kParamCount) +
                          " parameters (got shape " + std::to_string(x.ndim() ? x.shape(0) : 0) + ")");
  return std::vector<double>(x.data(), x.data() + kParamCount);
}

DoubleArray Positions(const std::vector<Eigen::Vector3d>& v, int frames, int joints) {
  DoubleArray out({py::ssize_t(frames), py::ssize_t(joints), py::ssize_t(3)});
  double* d = out.mutable_data();
  for (size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k) d[3 * i + k] = v[i][k];
  return out;
}

py::dict ReportDict(const WalkObjective& o) {
  const FitReport r = o.Report();
  py::dict d;
  d["objective"] = r.objective;
  d["mpjpe_m"] = r.mpjpe_m;
  d["max_joint_error_m"] = r.max_joint_error_m;
  d["worst_joint"] = r.worst_joint >= 0 ? o.skeleton().names[r.worst_joint] : std::string();
  d["peak_error_m"] = r.peak_error_m;
  py::dict per_joint;
  for (int j = 0; j < o.joint_count(); ++j) per_joint[py::str(o.skeleton().names[j])] = r.joint_errors_m[j];
  d["joint_errors_m"] = per_joint;
  return d;
}

py::dict TargetDict(const CycleTarget& t) {
  py::dict d;
  d["cycle"] = t.cycle_index;
  d["foot"] = SideName(t.foot);
  d["start_frame"] = t.start_frame;
  d["end_frame"] = t.end_frame;
  d["phase_offset"] = t.phase_offset;
  d["duration_s"] = t.duration_s;
  d["stride_m"] = t.stride_m;
  d["step_length_m"] = t.step_length_m;
  d["step_height_m"] = t.step_height_m;
  d["leg_length_m"] = t.leg_length_m;
  d["frames_per_cycle"] = t.frames_per_cycle;
  return d;
}

// A flag Python code (a UI, a signal handler) sets to stop a running anneal.
struct CancelFlag {
  std::atomic<bool> value{false};
};

py::dict ResultDict(const AnnealResult& r) {
  py::dict d;
  d["best_x"] = DoubleArray(py::ssize_t(r.best_x.size()), r.best_x.data());
  d["best_f"] = r.best_f;
  d["evaluations"] = r.evaluations;
  d["seconds"] = r.seconds;
  d["stop"] = AnnealStopName(r.stop);
  d["chains"] = r.chains;
  d["threads"] = r.threads;
  d["reheats"] = r.reheats;
  d["exchanges"] = r.exchanges;
  d["initial_temperature"] = r.initial_temperature;
  d["final_temperature"] = r.final_temperature;
  return d;
}

}  // namespace

void BindTuner(py::module_& m) {
  py::class_<ClipFit, std::shared_ptr<ClipFit>>(m, "ClipFit",
                                                "A clip prepared for fitting: joint roles, world positions, gait.")
      .def_property_readonly("source", [](const ClipFit& f) { return f.source; })
      .def_property_readonly("joint_names", [](const ClipFit& f) { return f.skeleton.names; })
      .def_property_readonly("frame_count", [](const ClipFit& f) { return f.frame_count; })
      .def_property_readonly("fps", [](const ClipFit& f) { return f.fps; })
      .def_property_readonly("leg_length_m", [](const ClipFit& f) { return f.gait.leg_length_m; })
      .def_property_readonly("role_preset", [](const ClipFit& f) { return f.roles.preset; })
      .def_property_readonly(
          "limb_joints",
          [](const ClipFit& f) {
            py::dict d;
            for (int s = 0; s < 2; ++s) d[SideName(Side(s))] = LimbDict(f.roles.side[s]);
            d["pelvis"] = f.roles.pelvis;
            return d;
          },
          "Joint indices of the pelvis and of each side's limbs ('L', 'R'), -1 when unmapped.")
      .def_property_readonly(
          "cycles",
          [](const ClipFit& f) {
            py::list out;
            for (const GaitCycle& c : f.gait.cycles) {
              py::dict d;
              d["foot"] = SideName(c.foot);
              d["start_frame"] = c.start_frame;
              d["end_frame"] = c.end_frame;
              out.append(d);
            }
            return out;
          },
          "Gait cycles (heel strike to heel strike of one foot), by start frame.")
      .def("__repr__", [](const ClipFit& f) {
        return "<walktune ClipFit '" + f.source + "': " + std::to_string(f.gait.cycles.size()) + " cycles>";
      });

  m.def(
      "prepare_clip_fit",
      [](const ImportedClip& clip, const std::string& preset) {
        py::gil_scoped_release release;
        return std::make_shared<ClipFit>(PrepareClipFit(clip, preset));
      },
      py::arg("clip"), py::arg("role_preset") = "auto",
      "Maps joint roles, runs FK and the gait analysis of a Clip, once for every cycle to be fitted.");

  py::class_<WalkObjective, std::shared_ptr<WalkObjective>>(
      m, "WalkObjective",
      "Eq. 1 on one gait cycle: weighted sum over frames and joints of procedure-to-MoCap distances "
      "(metres). Calling it on a vector of 194 parameters is a full evaluation (GIL released) that "
      "becomes the current state.")
      .def_property_readonly("dimension", &WalkObjective::dimension)
      .def_property_readonly("lower", [](const WalkObjective& o) { return DoubleArray(kParamCount, o.lower().data()); })
      .def_property_readonly("upper", [](const WalkObjective& o) { return DoubleArray(kParamCount, o.upper().data()); })
      .def_property_readonly("parameter_names",
                             [](const WalkObjective&) {
                               std::vector<std::string> names;
                               for (const ParamSpec& p : ParamTable()) names.push_back(p.name);
                               return names;
                             },
                             "The 194 parameter names, in vector order.")
      .def_property_readonly("leg_length_m", [](const WalkObjective& o) { return o.target().leg_length_m; })
      .def_property_readonly("frames_per_cycle", &WalkObjective::frames_per_cycle)
      .def_property_readonly("joint_count", &WalkObjective::joint_count)
      .def_property_readonly("joint_names", [](const WalkObjective& o) { return o.skeleton().names; })
      .def_property_readonly("parents", [](const WalkObjective& o) { return o.skeleton().parents; })
      .def_property_readonly("weights", [](const WalkObjective& o) { return o.weights(); })
      .def_property_readonly("rest_rotations_identity",
                             [](const WalkObjective& o) {
                               for (const auto& q : o.skeleton().rest_rotations)
                                 if (q.w() != 1.0) return false;
                               return true;
                             })
      .def_property_readonly("target_info", [](const WalkObjective& o) { return TargetDict(o.target()); })
      .def_property_readonly("state", [](const WalkObjective& o) { return DoubleArray(kParamCount, o.state().data()); })
      .def_property_readonly("value", &WalkObjective::value)
      .def(
          "__call__",
          [](WalkObjective& o, const DoubleArray& x) {
            std::vector<double> v = ToParams(x, "x");
            py::gil_scoped_release release;
            return o.Reset(v);
          },
          py::arg("x"))
      .def(
          "reset",
          [](WalkObjective& o, const DoubleArray& x) {
            std::vector<double> v = ToParams(x, "x");
            py::gil_scoped_release release;
            return o.Reset(v);
          },
          py::arg("x"), "Full evaluation; x becomes the current state.")
      .def(
          "propose",
          [](WalkObjective& o, const std::vector<int>& indices, const std::vector<double>& values) {
            if (indices.size() != values.size() || indices.empty())
              throw py::value_error("propose: indices and values must be non-empty and of the same length");
            for (size_t k = 0; k < indices.size(); ++k) {
              const int i = indices[k];
              if (i < 0 || i >= kParamCount)
                throw py::value_error("propose: parameter index " + std::to_string(i) + " is out of range");
              if (!(values[k] >= o.lower()[i] && values[k] <= o.upper()[i]))
                throw py::value_error(std::string("propose: value of parameter '") + Param(i).name +
                                      "' is outside its bounds");
            }
            py::gil_scoped_release release;
            return o.Propose(indices.data(), values.data(), int(indices.size()));
          },
          py::arg("indices"), py::arg("values"),
          "Value with a few parameters changed, re-evaluating only what they influence; the state is kept.")
      .def("accept", &WalkObjective::Accept, "Makes the last proposal the current state.")
      .def(
          "hold",
          [](WalkObjective& o, const std::string& name, double value) {
            const int i = FindParam(name);
            if (i < 0) throw py::value_error("hold: no parameter named '" + name + "'");
            py::gil_scoped_release release;
            o.Hold(i, value);
          },
          py::arg("name"), py::arg("value"),
          "Holds a parameter at a value: its lower and upper bounds become the value (anneal leaves it "
          "there; clones keep it) and the state is reset with it.")
      .def("report", [](const WalkObjective& o) { return ReportDict(o); },
           "Fit of the current state: objective, mpjpe_m, max_joint_error_m, worst_joint, peak_error_m, "
           "joint_errors_m.")
      .def(
          "procedure_positions",
          [](const WalkObjective& o) {
            return Positions(o.ProcedurePositions(), o.frames_per_cycle(), o.joint_count());
          },
          "(K,J,3) procedure joint positions of the current state, walking frame.")
      .def_property_readonly(
          "target_positions",
          [](const WalkObjective& o) { return Positions(o.target().positions, o.frames_per_cycle(), o.joint_count()); },
          "(K,J,3) MoCap joint positions of the cycle, resampled, walking frame.")
      .def(
          "local_poses",
          [](const WalkObjective& o) {
            const int K = o.frames_per_cycle(), J = o.joint_count();
            DoubleArray t = Positions(o.local_translations(), K, J);
            DoubleArray q({py::ssize_t(K), py::ssize_t(J), py::ssize_t(4)});
            double* d = q.mutable_data();
            const auto& r = o.local_rotations();
            for (size_t i = 0; i < r.size(); ++i) {
              d[4 * i + 0] = r[i].w();
              d[4 * i + 1] = r[i].x();
              d[4 * i + 2] = r[i].y();
              d[4 * i + 3] = r[i].z();
            }
            return py::make_tuple(t, q);
          },
          "Local poses of the current state: translations (K,J,3) and pose rotations (K,J,4, w x y z).")
      .def(
          "fk_distance",
          [](const WalkObjective& o, const DoubleArray& t, const DoubleArray& q, double step_length_m) {
            const int K = o.frames_per_cycle(), J = o.joint_count();
            if (t.ndim() != 3 || t.shape(0) != K || t.shape(1) != J || t.shape(2) != 3 || q.ndim() != 3 ||
                q.shape(0) != K || q.shape(1) != J || q.shape(2) != 4)
              throw py::value_error("fk_distance: expected translations (K,J,3) and rotations (K,J,4)");
            std::vector<Eigen::Vector3d> tv(size_t(K) * J);
            std::vector<Eigen::Quaterniond> qv(size_t(K) * J);
            const double* td = t.data();
            const double* qd = q.data();
            for (size_t i = 0; i < tv.size(); ++i) {
              tv[i] = Eigen::Vector3d(td[3 * i], td[3 * i + 1], td[3 * i + 2]);
              qv[i] = Eigen::Quaterniond(qd[4 * i], qd[4 * i + 1], qd[4 * i + 2], qd[4 * i + 3]);
            }
            py::gil_scoped_release release;
            return o.FkDistance(tv.data(), qv.data(), step_length_m);
          },
          py::arg("translations"), py::arg("rotations"), py::arg("step_length_m"),
          "The FK + distance half of an evaluation on given local poses (for benchmarks).")
      .def(
          "fk_distance_repeat",
          [](const WalkObjective& o, int repeats) {
            double f = 0.0;
            py::gil_scoped_release release;
            const double L = o.state()[kStepLength] * o.target().leg_length_m;
            for (int r = 0; r < repeats; ++r) f = o.FkDistanceOfState(L);
            return f;
          },
          py::arg("repeats"),
          "Runs the FK + distance half on the current local poses, as the objective holds them, `repeats` "
          "times (benchmarks); returns f.")
      .def_property_readonly("fk_width", &WalkObjective::fk_width,
                             "Doubles per register of the FK kernel in use (1, 2, 4 or 8; the same bits at every width).")
      .def(
          "reset_repeat",
          [](WalkObjective& o, const DoubleArray& x, int repeats) {
            std::vector<double> v = ToParams(x, "x");
            py::gil_scoped_release release;
            double f = 0.0;
            for (int r = 0; r < repeats; ++r) f = o.Reset(v);
            return f;
          },
          py::arg("x"), py::arg("repeats"), "Full evaluation `repeats` times (benchmarks); returns f.")
      .def(
          "propose_repeat",
          [](WalkObjective& o, int repeats) {
            py::gil_scoped_release release;
            const std::vector<double> x = o.state();
            double f = 0.0;
            for (int r = 0; r < repeats; ++r) {
              const int i = r % kParamCount;
              const double v = 0.5 * (x[i] + (r % 2 ? o.lower()[i] : o.upper()[i]));
              f = o.Propose(&i, &v, 1);
            }
            return f;
          },
          py::arg("repeats"),
          "`repeats` one-parameter proposals cycling over every parameter (benchmarks); returns the last value.");

  m.def(
      "make_cycle_objective",
      [](const ClipFit& fit, int cycle, int frames_per_cycle, double body, double feet, double hands,
         const std::vector<double>& per_joint) {
        CycleTargetOptions to;
        to.frames_per_cycle = frames_per_cycle;
        JointWeightOptions wo;
        wo.body = body;
        wo.feet = feet;
        wo.hands = hands;
        wo.per_joint = per_joint;
        py::gil_scoped_release release;
        return std::shared_ptr<WalkObjective>(MakeCycleObjective(fit, cycle, to, wo));
      },
      py::arg("fit"), py::arg("cycle"), py::arg("frames_per_cycle") = 60, py::arg("body") = 1.0,
      py::arg("feet") = 3.0, py::arg("hands") = 2.0, py::arg("per_joint") = std::vector<double>(),
      "The objective of one cycle of a ClipFit, its state at the default parameters.");

  m.def("default_cycle", [](const ClipFit& f) { return SteadiestCycle(f); },
        "The cycle tuned when none is named: the steadiest, whose last pose repeats its first most closely.");

  py::class_<CancelFlag, std::shared_ptr<CancelFlag>>(m, "CancelFlag", "Set it to stop a running anneal.")
      .def(py::init<>())
      .def("set", [](CancelFlag& c) { c.value.store(true); })
      .def("clear", [](CancelFlag& c) { c.value.store(false); })
      .def("is_set", [](const CancelFlag& c) { return c.value.load(); });

  m.def(
      "anneal",
      [](std::shared_ptr<WalkObjective> objective, const DoubleArray& start, uint64_t seed, int threads, int chains,
         int64_t max_evaluations, double time_limit_seconds, py::object progress, double progress_hz,
         std::shared_ptr<CancelFlag> cancel, py::dict extra) {
        AnnealOptions o;
        o.seed = seed;
        o.threads = threads;
        o.chains = chains;
        o.max_evaluations = max_evaluations;
        o.time_limit_seconds = time_limit_seconds;
        o.progress_hz = progress_hz;
        for (auto item : extra) {
          const std::string key = py::str(item.first);
          if (key == "exchange_interval") o.exchange_interval = item.second.cast<int>();
          else if (key == "adopt_probability") o.adopt_probability = item.second.cast<double>();
          else if (key == "calibration_moves") o.calibration_moves = item.second.cast<int>();
          else if (key == "initial_acceptance") o.initial_acceptance = item.second.cast<double>();
          else if (key == "final_temperature_ratio") o.final_temperature_ratio = item.second.cast<double>();
          else if (key == "initial_step") o.initial_step = item.second.cast<double>();
          else if (key == "max_move_coordinates") o.max_move_coordinates = item.second.cast<int>();
          else if (key == "stall_evaluations") o.stall_evaluations = item.second.cast<int64_t>();
          else if (key == "reheat_factor") o.reheat_factor = item.second.cast<double>();
          else if (key == "cauchy_steps") o.cauchy_steps = item.second.cast<bool>();
          else throw py::value_error("anneal: unknown option '" + key + "'");
        }
        const std::vector<double> x0 = ToParams(start, "start");
        auto own_cancel = cancel ? cancel : std::make_shared<CancelFlag>();
        o.cancel = &own_cancel->value;
        // MPJPE of the best state, measured on a clone so the chains' objectives are untouched.
        std::shared_ptr<IncrementalObjective> probe(objective->Clone());
        auto* walk_probe = static_cast<WalkObjective*>(probe.get());
        o.best_metric = [walk_probe](const std::vector<double>& x) {
          walk_probe->Reset(x);
          return walk_probe->Report().mpjpe_m;
        };
        // The hook always runs, so Ctrl-C is noticed even without a Python callback: it takes the GIL,
        // checks for pending signals and calls the callback; an exception there cancels the run.
        bool interrupted = false;
        py::object callback_error;
        std::string callback_error_text;
        std::unique_ptr<py::error_already_set> pending;
        o.progress = [&](const AnnealProgress& p) {
          py::gil_scoped_acquire gil;
          if (own_cancel->value.load()) return;
          if (PyErr_CheckSignals() != 0) {
            pending = std::make_unique<py::error_already_set>();
            interrupted = pending->matches(PyExc_KeyboardInterrupt);
            own_cancel->value.store(true);
            return;
          }
          if (progress.is_none()) return;
          try {
            py::dict d;
            d["evaluations"] = p.evaluations;
            d["budget"] = p.budget;
            d["best_f"] = p.best_f;
            d["best_mpjpe_m"] = p.best_metric;
            d["temperature"] = p.temperature;
            d["seconds"] = p.seconds;
            progress(d);
          } catch (py::error_already_set& e) {
            interrupted = e.matches(PyExc_KeyboardInterrupt);
            pending = std::make_unique<py::error_already_set>(std::move(e));
            own_cancel->value.store(true);
          }
        };
        // Between progress reports (which come at exchanges), Ctrl-C is polled mid-epoch as well.
        o.poll = [&]() {
          py::gil_scoped_acquire gil;
          if (!pending && PyErr_CheckSignals() != 0) {
            pending = std::make_unique<py::error_already_set>();
            interrupted = pending->matches(PyExc_KeyboardInterrupt);
            own_cancel->value.store(true);
          }
        };
        AnnealResult r;
        {
          py::gil_scoped_release release;
          r = Anneal(*objective, x0, o);
        }
        if (pending && !interrupted) throw *pending;
        pending.reset();
        py::dict d = ResultDict(r);
        d["interrupted"] = interrupted;
        return d;
      },
      py::arg("objective"), py::arg("start"), py::arg("seed") = 1, py::arg("threads") = 1, py::arg("chains") = 0,
      py::arg("max_evaluations") = 200000, py::arg("time_limit_seconds") = 0.0, py::arg("progress") = py::none(),
      py::arg("progress_hz") = 10.0, py::arg("cancel") = nullptr, py::arg("options") = py::dict(),
      "Simulated annealing from `start` (GIL released). progress(dict) is called at most progress_hz times a "
      "second; Ctrl-C or a set CancelFlag stops the run with the best so far (result['stop'] == 'cancelled', "
      "result['interrupted'] for Ctrl-C). Same seed, chains and budget give the same result; with chains=0 "
      "the chain count is max(threads, 4). `options` sets advanced AnnealOptions by name.");
}

}  // namespace walktune::python
