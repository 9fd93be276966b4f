// _softpath: the C++ side of `import softpath` (docs/python.md). It loads configs through the same
// loader as the CLI (a dict arrives as JSON text, which is YAML), prepares and runs an experiment
// with the GIL released, and calls back into Python once per step with the GIL held again. The
// Python package softpath/ (softpath/__init__.py) turns the output directory into dicts and numpy
// arrays.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "core/Error.h"
#include "experiments/ConfigLoader.h"
#include "experiments/Experiment.h"
#include "experiments/JsonForms.h"

namespace py = pybind11;
namespace sx = softpath::experiments;
using softpath::core::ExperimentConfig;
using softpath::planning::StepRecord;

namespace {

// Without a Python callback, Ctrl-C is looked for this often (it needs the GIL).
constexpr auto kSignalCheckPeriod = std::chrono::milliseconds(50);

// One run from Python: the step hook takes the GIL, lets Python run its signal handlers (Ctrl-C
// raises KeyboardInterrupt there) and calls the user's callback. A callback that returns False,
// raises, or a KeyboardInterrupt stops the run as SIGINT stops the CLI's: the path query ends at
// its next step with "interrupted" and the output directory is written. The Python error, if
// any, is raised once the output is complete.
class PythonRun {
 public:
  explicit PythonRun(py::object callback) : callback_(std::move(callback)) {}

  void onStep(const StepRecord& record) {
    const auto now = std::chrono::steady_clock::now();
    if (callback_.is_none() && now - last_check_ < kSignalCheckPeriod) return;
    last_check_ = now;
    py::gil_scoped_acquire gil;
    if (error_) return;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!callback_.is_none()) {
        const py::object keep_going = callback_(record);
        if (!keep_going.is_none() && !keep_going.cast<bool>()) stop_.store(true);
      }
    } catch (py::error_already_set& e) {
      error_.emplace(std::move(e));
      stop_.store(true);
    }
  }

  // Returns exit code, summary line and result.json's text; raises the stored Python error.
  py::tuple run(const ExperimentConfig& config, const std::string& out_dir, bool progress) {
    std::optional<sx::RunSummary> summary;
    {
      py::gil_scoped_release release;
      sx::PreparedExperiment experiment = sx::prepareExperiment(config);
      sx::RunOptions options;
      options.out_dir = out_dir;
      options.progress = progress;
      options.interrupt = &stop_;
      options.on_step = [this](const StepRecord& r) { onStep(r); };
      summary = sx::runExperiment(experiment, options);
    }
    if (error_) {
      py::error_already_set e = std::move(*error_);
      error_.reset();
      throw e;
    }
    return py::make_tuple(summary->exit_code, summary->line, summary->result_json);
  }

 private:
  py::object callback_;
  std::atomic<bool> stop_{false};
  std::optional<py::error_already_set> error_;
  std::chrono::steady_clock::time_point last_check_{};
};

}  // namespace

PYBIND11_MODULE(_softpath, m) {
  m.doc() = "softpath's C++ core: config loading and runs (use the softpath package)";
  // Bad input, with the message the CLI prints after "error: " (file, key, line).
  py::register_exception<softpath::core::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<softpath::core::IoError>(m, "IoError", PyExc_OSError);

  py::class_<ExperimentConfig>(m, "Config")
      .def_readonly("name", &ExperimentConfig::name)
      .def_readonly("seed", &ExperimentConfig::seed)
      .def("to_json", [](const ExperimentConfig& c) { return sx::configToJson(c).dump(); })
      .def("to_yaml", &sx::configToYaml);

  py::class_<StepRecord>(m, "StepRecord")
      .def_readonly("step", &StepRecord::step)
      .def_readonly("t", &StepRecord::t)
      .def_readonly("centroid", &StepRecord::centroid)
      .def_readonly("volume", &StepRecord::volume)
      .def_readonly("energy", &StepRecord::energy)
      .def_readonly("max_strain", &StepRecord::max_strain)
      .def_readonly("min_clearance", &StepRecord::min_clearance)
      .def_readonly("target_milestone", &StepRecord::target_milestone)
      .def_readonly("drive_scale", &StepRecord::drive_scale)
      .def_readonly("penetration", &StepRecord::penetration)
      .def("__repr__", [](const StepRecord& r) {
        return "<StepRecord step " + std::to_string(r.step) + " t " + std::to_string(r.t) + ">";
      });

  m.def("load_config", &sx::loadConfig, py::arg("path"), py::arg("overrides"),
        py::call_guard<py::gil_scoped_release>(),
        "A config file through the CLI's loader; overrides are --set strings key.path=value.");
  m.def("parse_config", &sx::parseConfig, py::arg("text"), py::arg("source_name"),
        py::arg("base_dir"), py::arg("overrides"), py::call_guard<py::gil_scoped_release>(),
        "Config text (YAML or JSON) through the CLI's loader, named source_name in messages.");
  m.def(
      "run",
      [](const ExperimentConfig& config, const std::string& out_dir, py::object on_step,
         bool progress) { return PythonRun(std::move(on_step)).run(config, out_dir, progress); },
      py::arg("config"), py::arg("out_dir"), py::arg("on_step") = py::none(),
      py::arg("progress") = false,
      "Runs a config into out_dir as `softpath run` does: (exit_code, summary line, result.json "
      "text).");
}
