/// @file
/// The catch Monte Carlo in Python (docs/catching.md, docs/python.md): `catch_run`, one
/// scenario of `parallax_catch`'s space with one case and its trace, and `catch_plan`, every
/// scenario × case of a plan. Both run the program's own code (apps/catch/catch_runs.hpp) with
/// the GIL released; a run's row has runs.csv's columns, by the same names, as full doubles.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "catch/catch_runs.hpp"
#include "module.hpp"
#include "parallax/sim/trajectory_file.hpp"

namespace parallax::python {
namespace {

using catching::Plan;

/// One run's columns as a dict (numbers as float, integers as int, text as str).
struct RowDict final : catching::ColumnSink {
  py::dict row;
  void number(const char* name, double v) override { row[name] = v; }
  void integer(const char* name, long v) override { row[name] = v; }
  void text(const char* name, const std::string& v) override { row[name] = v; }
};

/// Many runs' columns, gathered per column in runs.csv's order.
struct Columns final : catching::ColumnSink {
  enum class Kind { number, integer, text };
  struct Column {
    std::string name;
    Kind kind;
    std::vector<double> numbers;
    std::vector<std::int64_t> integers;
    std::vector<std::string> texts;
  };
  std::vector<Column> columns;
  std::size_t next = 0;  // the column the next value goes to
  Column& at(const char* name, Kind kind) {
    if (next == columns.size()) columns.push_back({name, kind, {}, {}, {}});
    return columns[next++];
  }
  void number(const char* name, double v) override { at(name, Kind::number).numbers.push_back(v); }
  void integer(const char* name, long v) override { at(name, Kind::integer).integers.push_back(v); }
  void text(const char* name, const std::string& v) override {
    at(name, Kind::text).texts.push_back(v);
  }
  /// A dict of numpy arrays: float64, int64, or str.
  py::dict arrays() const {
    py::dict out;
    const py::object np_array = py::module_::import("numpy").attr("array");
    for (const Column& c : columns) {
      if (c.kind == Kind::number)
        out[c.name.c_str()] =
            py::array_t<double>(static_cast<py::ssize_t>(c.numbers.size()), c.numbers.data());
      else if (c.kind == Kind::integer)
        out[c.name.c_str()] = py::array_t<std::int64_t>(static_cast<py::ssize_t>(c.integers.size()),
                                                        c.integers.data());
      else
        out[c.name.c_str()] = np_array(py::cast(c.texts), py::arg("dtype") = "str");
    }
    return out;
  }
};

std::vector<std::string> names_of(const py::object& o, const char* what) {
  if (py::isinstance<py::str>(o)) return {o.cast<std::string>()};
  try {
    return o.cast<std::vector<std::string>>();
  } catch (const py::cast_error&) {
    throw py::type_error(std::string("parallax: ") + what + " must be a name or a list of names");
  }
}

/// The plan of the keywords both calls share. Bad values: ValueError with the C++ message.
Plan plan_of(int scenarios, const std::string& setting, bool from_pixels, unsigned seed_base,
             const py::object& duration, const py::object& speed_max,
             const py::object& trajectory) {
  Plan plan;
  if (setting != "parallax" && setting != "thesis")
    throw py::value_error("parallax: setting must be 'parallax' or 'thesis', not '" + setting +
                          "'");
  plan.setting = setting == "thesis" ? thesis::Setting::thesis : thesis::Setting::parallax;
  plan.from_pixels = from_pixels;
  plan.seed_base = seed_base;
  if (scenarios < 1) throw py::value_error("parallax: scenarios must be >= 1");
  plan.scenarios = scenarios;
  if (!duration.is_none()) plan.space.duration = duration.cast<double>();
  if (!speed_max.is_none()) plan.space.speed_max = speed_max.cast<double>();
  plan.space.validate();  // std::invalid_argument → ValueError, naming the range
  if (!trajectory.is_none())
    plan.trajectory = sim::load_trajectory(py::str(trajectory).cast<std::string>());
  return plan;
}

/// A trace (sim::TraceRow every 10 control cycles) as a dict of numpy arrays, one row per
/// sample: t (T,), q (T, 6), sensor_position (T, 3), twist (T, 6), features_px,
/// predicted_px and error_px (T, M), status, visible, grasp_error_mm, grasp_error_deg and
/// limited (T,).
py::dict trace_arrays(const std::vector<sim::TraceRow>& trace) {
  const auto rows = static_cast<py::ssize_t>(trace.size());
  const auto width = [&](auto member) {
    return trace.empty() ? py::ssize_t(0) : static_cast<py::ssize_t>((trace[0].*member).size());
  };
  const auto matrix = [&](auto member) {
    py::array_t<double> a({rows, width(member)});
    auto w = a.mutable_unchecked<2>();
    for (py::ssize_t i = 0; i < rows; ++i)
      for (py::ssize_t j = 0; j < w.shape(1); ++j) w(i, j) = (trace[i].*member)(j);
    return a;
  };
  py::array_t<double> t(rows);
  py::array_t<double> grasp_mm(rows), grasp_deg(rows);
  py::array_t<int> status(rows), visible(rows);
  py::array_t<bool> limited(rows);
  for (py::ssize_t i = 0; i < rows; ++i) {
    t.mutable_at(i) = trace[i].t;
    grasp_mm.mutable_at(i) = trace[i].grasp_error_mm;
    grasp_deg.mutable_at(i) = trace[i].grasp_error_deg;
    status.mutable_at(i) = static_cast<int>(trace[i].status);
    visible.mutable_at(i) = trace[i].visible;
    limited.mutable_at(i) = trace[i].limited;
  }
  py::dict d;
  d["t"] = t;
  d["q"] = matrix(&sim::TraceRow::q);
  d["sensor_position"] = matrix(&sim::TraceRow::sensor_position);
  d["twist"] = matrix(&sim::TraceRow::twist);
  d["features_px"] = matrix(&sim::TraceRow::features_px);
  d["predicted_px"] = matrix(&sim::TraceRow::predicted_px);
  d["error_px"] = matrix(&sim::TraceRow::error_px);
  d["status"] = status;
  d["visible"] = visible;
  d["grasp_error_mm"] = grasp_mm;
  d["grasp_error_deg"] = grasp_deg;
  d["limited"] = limited;
  return d;
}

}  // namespace

void bind_catch(py::module_& m) {
  m.attr("has_catch") = true;
  m.def(
      "catch_run",
      [](int scenario, const std::string& sensor, const std::string& predictor,
         const py::object& law, bool from_pixels, const std::string& setting, unsigned seed_base,
         const py::object& duration, const py::object& speed_max, const py::object& trajectory,
         bool trace) {
        if (scenario < 0) throw py::value_error("parallax: scenario must be >= 0");
        if ((predictor == "default" || predictor == "default_cv") && !law.is_none())
          throw py::value_error(
              "parallax: the default configurations have their own law (predictor_ff); give "
              "law= only with another predictor");
        const std::string law_name = law.is_none() ? "pi" : law.cast<std::string>();
        Plan plan =
            plan_of(scenario + 1, setting, from_pixels, seed_base, duration, speed_max, trajectory);
        plan.cases = catching::make_cases({sensor}, {predictor}, {law_name});
        catching::RunResult result;
        std::vector<sim::TraceRow> rows;
        {
          py::gil_scoped_release free;
          const sim::ScenarioDraw d = catching::scenario_draw(plan, scenario);
          result = catching::run_one(plan, scenario, d, plan.cases[0], trace ? &rows : nullptr);
        }
        RowDict row;
        catching::for_each_column(result, row);
        return py::make_tuple(row.row,
                              trace ? py::object(trace_arrays(rows)) : py::object(py::none()));
      },
      py::arg("scenario") = 0, py::arg("sensor") = "verged", py::arg("predictor") = "default",
      py::arg("law") = py::none(), py::kw_only(), py::arg("from_pixels") = false,
      py::arg("setting") = "parallax", py::arg("seed_base") = 1u, py::arg("duration") = py::none(),
      py::arg("speed_max") = py::none(), py::arg("trajectory") = py::none(),
      py::arg("trace") = true,
      "One run of parallax_catch: scenario `scenario` (seed seed_base + scenario) of the scenario "
      "space with one sensor (mono, parallel, verged), predictor (default, default_cv, raw, kf, "
      "ca, imm, imm_turn, rls, ekf, ukf) and law (pi, ff; not with the defaults). Returns (row, "
      "trace): row has runs.csv's "
      "columns by name (full doubles), trace a dict of numpy arrays (t, q, sensor_position, "
      "twist, features_px, predicted_px, error_px, status, visible, grasp_error_mm, "
      "grasp_error_deg, limited; every 10 ms) or None. The "
      "GIL is released during the run.");
  m.def(
      "catch_plan",
      [](int scenarios, const py::object& sensors, const py::object& predictors,
         const py::object& laws, bool from_pixels, const std::string& setting, unsigned seed_base,
         const py::object& duration, const py::object& speed_max, const py::object& trajectory,
         int jobs) {
        Plan plan =
            plan_of(scenarios, setting, from_pixels, seed_base, duration, speed_max, trajectory);
        if (jobs < 0) throw py::value_error("parallax: jobs must be >= 0 (0: one per core)");
        plan.jobs = jobs;
        plan.cases =
            catching::make_cases(names_of(sensors, "sensors"), names_of(predictors, "predictors"),
                                 names_of(laws, "laws"));
        if (plan.cases.empty())
          throw py::value_error("parallax: no case (empty sensors or predictors)");
        std::vector<catching::RunResult> results;
        {
          py::gil_scoped_release free;
          results = catching::run_plan(plan);
        }
        Columns columns;
        for (const catching::RunResult& r : results) {
          columns.next = 0;
          catching::for_each_column(r, columns);
        }
        return columns.arrays();
      },
      py::arg("scenarios") = 100,
      py::arg("sensors") = std::vector<std::string>{"mono", "parallel", "verged"},
      py::arg("predictors") = std::vector<std::string>{"default"},
      py::arg("laws") = std::vector<std::string>{"pi"}, py::kw_only(),
      py::arg("from_pixels") = false, py::arg("setting") = "parallax", py::arg("seed_base") = 1u,
      py::arg("duration") = py::none(), py::arg("speed_max") = py::none(),
      py::arg("trajectory") = py::none(), py::arg("jobs") = 0,
      "parallax_catch's Monte Carlo: every scenario (0 … scenarios−1) × sensor × predictor × law "
      "(each predictor but 'default' with every law), on `jobs` threads (0: one per core), in "
      "scenario-then-case order. Returns runs.csv as a dict of numpy columns by name (float64, "
      "int64 or str). The GIL is released during the runs.");
}

}  // namespace parallax::python
