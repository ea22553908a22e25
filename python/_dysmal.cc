// The Python binding (docs/python.md): a Simulation built from a pipeline's JSON text with the
// programs' own loader and validation, stepped from Python, its node arrays handed to NumPy as
// views of the engine's memory (no copy). The package python/dysmal/ wraps this module.
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <signal.h>

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/BuildInfo.h"
#include "engine/Checkpoint.h"
#include "engine/Geometry.h"
#include "engine/Lifecycle.h"
#include "engine/Output.h"
#include "engine/Params.h"
#include "engine/Pipeline.h"
#include "engine/Simulation.h"
#include "engine/StopSignal.h"
#include "studies/shear/ShearRun.h"
#include "support/AppSupport.h"

namespace py = pybind11;
using namespace dysmal;

namespace {

class PySimulation {
 public:
  // text: the pipeline as JSON; base_dir: where its relative paths (a state file) are read from.
  PySimulation(const std::string& text, const std::string& base_dir, const std::string& checkpoint,
               bool allow_other_build) {
    json raw;
    try {
      raw = json::parse(text);
    } catch (const json::parse_error& e) {
      throw ConfigError("", std::string("not valid JSON: ") + e.what());
    }
    if (!raw.is_object()) throw ConfigError("", "a pipeline is a JSON object");
    // From Python nothing is written unless the pipeline names a folder.
    if (!raw.contains("output") || !raw["output"].is_object() || !raw["output"].contains("dir"))
      raw["output"]["dir"] = "";
    Params root(raw, "", &resolved_);
    lp_ = load_pipeline(root, {base_dir});
    root.finish();
    Simulation& sim = *lp_.sim;
    sim.pipeline_hash = pipeline_hash(resolved_);
    if (!sim.output_dir.empty()) {
      prepare_output_dir(sim.output_dir, lp_.overwrite);
      write_file_atomic(sim.output_dir + "/pipeline.json", resolved_.dump(2) + "\n");
    }
    if (!checkpoint.empty()) restore(checkpoint, allow_other_build);
  }

  // The state (with forces and masses: the next step continues bit for bit), the observables'
  // windows and the averaging switch, in the engine's checkpoint format.
  void checkpoint(const std::string& path) {
    const Simulation& sim = *lp_.sim;
    write_run_checkpoint(
        sim, {{"program", "python"}, {"averaging", sim.averaging}, {"started", started_}}, path);
  }

  // Runs n steps; the first call starts the run (the integrator primes, observables open).
  long long step(long long n) {
    if (n < 0) throw py::value_error("step(n): n must be >= 0");
    Simulation& sim = *lp_.sim;
    if (!started_) {
      sim.start(resumed_);
      started_ = true;
    }
    const Layout before = layout(sim.state);
    long long done;
    {
      py::gil_scoped_release release;
      done = sim.run_steps(n);
    }
    if (layout(sim.state) != before) ++generation_;  // (a split: views of the old arrays are stale)
    return done;
  }
  void finish() {
    if (started_) lp_.sim->finish();
  }

  Simulation& sim() { return *lp_.sim; }

  // From checkpoint(): the same pipeline (by its hash), then the state and the windows; the
  // first step starts the run as a resumed one (the integrator keeps the saved forces).
  void restore(const std::string& path, bool allow_other_build) {
    Simulation& sim = *lp_.sim;
    const json c = read_run_checkpoint(sim, path, "python", "checkpoint", allow_other_build);
    const json driver = restore_modules(sim, c, path, "checkpoint");
    sim.averaging = driver.at("averaging").get<bool>();
    resumed_ = driver.at("started").get<bool>();
  }
  // Where the arrays a view can see live, and how long they are: a split or any other resize
  // changes it, and every view taken before is stale.
  using Layout = std::vector<std::pair<const void*, std::size_t>>;
  static Layout layout(const State& s) {
    const NodeArrays& n = s.nodes;
    const BubbleArrays& b = s.bubbles;
    return {{n.x.data(), n.x.size()},
            {n.y.data(), n.y.size()},
            {n.vx.data(), n.vx.size()},
            {n.vy.data(), n.vy.size()},
            {n.fx.data(), n.fx.size()},
            {n.fy.data(), n.fy.size()},
            {b.first.data(), b.first.size()},
            {b.count.data(), b.count.size()},
            {b.gas_constant.data(), b.gas_constant.size()},
            {b.nominal_radius.data(), b.nominal_radius.size()}};
  }
  long long run_steps() const { return lp_.steps; }
  std::string resolved() const { return resolved_.dump(); }
  std::uint64_t generation() const { return generation_; }

 private:
  json resolved_;
  LoadedPipeline lp_;
  bool started_ = false, resumed_ = false;
  std::uint64_t generation_ = 0;
};

// Saves Python's SIGTERM and SIGINT handlers and puts them back (and clears the engine's stop
// flag) when it goes, however the run it spans ends.
struct HandlersBack {
  struct sigaction term = {}, intr = {};
  HandlersBack() { sigaction(SIGTERM, nullptr, &term), sigaction(SIGINT, nullptr, &intr); }
  ~HandlersBack() {
    sigaction(SIGTERM, &term, nullptr), sigaction(SIGINT, &intr, nullptr);
    reset_stop_flag();
  }
  HandlersBack(const HandlersBack&) = delete;
  HandlersBack& operator=(const HandlersBack&) = delete;
};

// A 1-D NumPy view of one of the engine's arrays; the Simulation object is its base, so it lives
// as long as any view of it does.
template <typename T>
py::array_t<T> view(std::vector<T>& v, py::object owner) {
  return py::array_t<T>({v.size()}, {sizeof(T)}, v.data(), owner);
}

void bind_errors(py::module_& m) {
  static py::exception<ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      config_error(e.what());
    } catch (const BlowUp& e) {
      PyErr_SetString(PyExc_FloatingPointError, e.what());
    }
  });
}

void bind_shear_run(py::module_& m) {
  m.def(
      "shear_run",
      [](const std::string& config, const std::string& out, const std::string& resume, int threads,
         bool overwrite, bool relax_only, const std::vector<std::string>& sets, bool check,
         bool allow_other_build) {
        // The shear program's own run (studies/shear/ShearRun.cc). It installs its SIGTERM and
        // SIGINT handlers (a polite stop: checkpoint, return 75); Python's come back after it.
        ShearOptions o;
        o.config = config, o.out = out, o.resume = resume, o.threads = threads;
        o.overwrite = overwrite, o.relax_only = relax_only, o.sets = sets, o.check = check;
        o.allow_other_build = allow_other_build;
        const HandlersBack handlers_back;
        py::gil_scoped_release release;
        return run_shear_study(o);
      },
      py::arg("config"), py::arg("out") = "", py::arg("resume") = "", py::arg("threads") = 0,
      py::arg("overwrite") = false, py::arg("relax_only") = false,
      py::arg("sets") = std::vector<std::string>{}, py::arg("check") = false,
      py::arg("allow_other_build") = false);
}

// The run: made from a pipeline, stepped, checkpointed, finished; its clock and sizes.
void bind_run(py::class_<PySimulation>& c) {
  c.def(py::init<const std::string&, const std::string&, const std::string&, bool>(),
        py::arg("text"), py::arg("base_dir") = "", py::arg("checkpoint") = "",
        py::arg("allow_other_build") = false)
      .def("checkpoint", &PySimulation::checkpoint, py::arg("path"))
      .def("step", &PySimulation::step, py::arg("n") = 1)
      .def("finish", &PySimulation::finish)
      .def_property_readonly("run_steps", &PySimulation::run_steps)
      .def_property_readonly("resolved_text", &PySimulation::resolved)
      .def_property_readonly("generation", &PySimulation::generation)
      .def_property_readonly("time", [](PySimulation& s) { return s.sim().state.time; })
      .def_property_readonly("step_count", [](PySimulation& s) { return s.sim().state.step; })
      .def_property_readonly("dt", [](PySimulation& s) { return s.sim().dt(); })
      .def_property_readonly("node_count",
                             [](PySimulation& s) { return s.sim().state.node_count(); })
      .def_property_readonly("bubble_count",
                             [](PySimulation& s) { return s.sim().state.bubble_count(); });
}

// What a run is measured by: its arrays as NumPy views, the budget, energies and windows.
void bind_measures(py::class_<PySimulation>& c) {
  c.def("_view",
        [](py::object self, const std::string& name) -> py::object {
          PySimulation& s = self.cast<PySimulation&>();
          NodeArrays& n = s.sim().state.nodes;
          BubbleArrays& b = s.sim().state.bubbles;
          if (name == "x") return view(n.x, self);
          if (name == "y") return view(n.y, self);
          if (name == "vx") return view(n.vx, self);
          if (name == "vy") return view(n.vy, self);
          if (name == "fx") return view(n.fx, self);
          if (name == "fy") return view(n.fy, self);
          if (name == "first") return view(b.first, self);
          if (name == "count") return view(b.count, self);
          if (name == "gas_constant") return view(b.gas_constant, self);
          if (name == "nominal_radius") return view(b.nominal_radius, self);
          throw py::key_error("no array " + name);
        })
      .def("budget",
           [](PySimulation& s) {
             // The power budget's channels (spec 6), J accumulated since the run started.
             const EnergyLedger& e = s.sim().state.ledger;
             return std::map<std::string, double>{{"walls", e.walls},
                                                  {"films", e.films},
                                                  {"nonconservative", e.nonconservative},
                                                  {"post_kinetic", e.post_kinetic},
                                                  {"post_stored", e.post_stored}};
           })
      .def("energy",
           [](PySimulation& s) {
             const Simulation& sim = s.sim();
             return std::map<std::string, double>{{"kinetic", kinetic_energy(sim.state)},
                                                  {"total", sim.stored_energy()}};
           })
      .def_property(
          "averaging", [](PySimulation& s) { return s.sim().averaging; },
          [](PySimulation& s, bool on) { s.sim().averaging = on; })
      .def("begin_window",
           [](PySimulation& s) {
             for (auto& o : s.sim().observables) o->begin_window();
           })
      .def("window",
           [](PySimulation& s) {
             // Each observable's results over the window so far, in the pipeline's order.
             std::vector<std::pair<std::string, std::map<std::string, double>>> out;
             for (const auto& o : s.sim().observables) {
               std::map<std::string, double> values;
               for (const auto& [k, v] : o->window_results()) values[k] = v;
               out.emplace_back(o->type, values);
             }
             return out;
           })
      .def("areas",
           [](PySimulation& s) {
             const State& st = s.sim().state;
             std::vector<double> a(st.bubble_count());
             for (std::size_t k = 0; k < a.size(); ++k) a[k] = bubble_area(st, int(k));
             return a;
           })
      .def("pressures", [](PySimulation& s) {
        // p = n R T / (A dz) (spec, the ideal gas of each bubble)
        const State& st = s.sim().state;
        std::vector<double> p(st.bubble_count());
        for (std::size_t k = 0; k < p.size(); ++k)
          p[k] = st.bubbles.gas_constant[k] / (bubble_area(st, int(k)) * st.box.depth);
        return p;
      });
}

}  // namespace

PYBIND11_MODULE(_dysmal, m) {
  m.doc() = "The DySMaL engine's Python binding (docs/python.md); use the dysmal package.";
  install_logger();  // as the programs: info lines to stdout, warnings and errors to stderr
  bind_errors(m);
  m.def("engine_commit", [] { return std::string(engine_commit()); });
  m.def("engine_sources", [] { return std::string(engine_sources()); });
  bind_shear_run(m);
  py::class_<PySimulation> c(m, "Simulation");
  bind_run(c);
  bind_measures(c);
}
