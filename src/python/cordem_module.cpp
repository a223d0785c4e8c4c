// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The Python module `cordem` (docs/python.md). Each function declares its command on a CLI11 app exactly as the
// executable does, hands it the keyword arguments as that command's flags, and returns the command's JSON as Python
// objects: flags, defaults, checks and their messages are the command line's own.
#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/version.hpp"
#include "io/csv.hpp"

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace py = pybind11;

namespace {

using cordem::cli::JsonWork;
using Declare = JsonWork (*)(CLI::App&);

// The JSON as Python reads the command's JSON text: NaN and infinities, which the text holds as null, are None.
py::object to_python(const nlohmann::json& j) {
  using T = nlohmann::json::value_t;
  switch (j.type()) {
    case T::null:
      return py::none();
    case T::boolean:
      return py::bool_(j.get<bool>());
    case T::number_integer:
      return py::int_(j.get<std::int64_t>());
    case T::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case T::number_float: {
      const double v = j.get<double>();
      return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none());
    }
    case T::string:
      return py::str(j.get_ref<const std::string&>());
    case T::array: {
      py::list list;
      for (const auto& item : j) list.append(to_python(item));
      return list;
    }
    case T::object: {
      py::dict dict;
      for (const auto& [key, value] : j.items()) dict[py::str(key)] = to_python(value);
      return dict;
    }
    case T::binary:
    case T::discarded:
      break;
  }
  throw std::logic_error("a command's JSON holds a value JSON text cannot");
}

// Flags that only choose what the command line prints: a function always returns the JSON.
bool print_only(const std::string& name) { return name == "json" || name == "help"; }

// The command line a call stands for: keyword `post_window=0.002` is `--post-window=0.002`, True a flag given,
// None or False one left out, a list or tuple the flag once per item; positional arguments (and keywords named
// like them) are the command's positional arguments. `--name=value` keeps a value that starts with '-' a value.
std::vector<std::string> command_line(const CLI::App& cmd, const std::string& function, const py::args& args,
                                      const py::kwargs& kwargs) {
  std::vector<const CLI::Option*> positional;
  for (const CLI::Option* o : cmd.get_options()) {
    if (!o->nonpositional() && o->get_positional()) positional.push_back(o);
  }
  // A last positional that takes many values (analyze's paths) takes the remaining positional arguments too.
  const bool open_ended = !positional.empty() && positional.back()->get_expected_max() > 1;
  if (args.size() > positional.size() && !open_ended)
    throw py::type_error(fmt::format("{}() takes {} positional argument(s) but {} were given", function,
                                     positional.size(), args.size()));
  std::vector<std::string> flags;
  std::vector<std::vector<std::string>> positional_values(positional.size());
  const auto values = [](const py::handle& value) {
    std::vector<std::string> out;
    if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
      for (const py::handle item : value) out.push_back(py::str(item));
    } else {
      out.push_back(py::str(value));
    }
    return out;
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::vector<std::string> v = values(args[i]);
    auto& slot = positional_values[std::min(i, positional.size() - 1)];
    slot.insert(slot.end(), v.begin(), v.end());
  }
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::str(key);
    std::string flag = name;
    for (char& c : flag)
      if (c == '_') c = '-';
    const CLI::Option* option = print_only(name) ? nullptr : cmd.get_option_no_throw("--" + flag);
    std::size_t slot = positional.size();
    for (std::size_t i = 0; i < positional.size(); ++i)
      if (positional[i]->get_name() == name) slot = i;
    if (option == nullptr && slot == positional.size())
      throw py::type_error(fmt::format("{}() got an unexpected keyword argument '{}'", function, name));
    if (value.is_none()) continue;
    if (slot < positional.size()) {
      if (!positional_values[slot].empty())
        throw py::type_error(fmt::format("{}() got multiple values for argument '{}'", function, name));
      positional_values[slot] = values(value);
      continue;
    }
    if (option->get_expected_max() == 0) {
      if (!py::isinstance<py::bool_>(value))
        throw py::type_error(fmt::format("{}() argument '{}' is a flag: True or False", function, name));
      if (value.cast<bool>()) flags.push_back("--" + flag);
      continue;
    }
    if (py::isinstance<py::bool_>(value))
      throw py::type_error(fmt::format("{}() argument '{}' takes a value, not True or False", function, name));
    for (const std::string& v : values(value)) flags.push_back(fmt::format("--{}={}", flag, v));
  }
  std::vector<std::string> line{cmd.get_name()};
  line.insert(line.end(), flags.begin(), flags.end());
  line.emplace_back("--");
  for (const auto& v : positional_values) line.insert(line.end(), v.begin(), v.end());
  return line;
}

// Runs one command as `cordem NAME ...` would; bad input raises ValueError with the message the command line prints.
nlohmann::json run(Declare declare, const std::string& function, const py::args& args, const py::kwargs& kwargs) {
  CLI::App app{"cordem"};
  const JsonWork work = declare(app);
  const CLI::App& cmd = *app.get_subcommand(0);
  std::vector<std::string> line = command_line(cmd, function, args, kwargs);
  std::reverse(line.begin(), line.end());  // CLI11 takes a vector from its end
  try {
    app.parse(std::move(line));
  } catch (const CLI::ParseError& e) {
    throw py::value_error(e.what());
  }
  py::gil_scoped_release release;  // the work is C++ only, and calibrate runs for minutes
  return work();
}

// A time series CSV (bodies.csv, contacts.csv) as one float64 array per column, keyed by the header.
py::dict columns(const std::filesystem::path& path) {
  const cordem::io::CsvTable table = cordem::io::CsvTable::read(path);
  py::dict out;
  for (std::size_t c = 0; c < table.header().size(); ++c) {
    py::array_t<double> column(static_cast<py::ssize_t>(table.rows()));
    auto data = column.mutable_unchecked<1>();
    for (std::size_t r = 0; r < table.rows(); ++r) data(static_cast<py::ssize_t>(r)) = table.number(r, c);
    out[py::str(table.header()[c])] = column;
  }
  return out;
}

// The command's help, with the flags spelt as keyword arguments.
std::string docstring(Declare declare, const std::string& summary) {
  CLI::App app{"cordem"};
  declare(app);
  return summary +
         "\n\nKeyword arguments are the command's flags without the leading dashes and with '_' for '-' "
         "(--post-window: post_window); True gives a flag, a list repeats an option. Bad input raises ValueError "
         "with the command line's message.\n\n" +
         app.get_subcommand(0)->help();
}

void def_json_command(py::module_& m, const char* name, Declare declare, const std::string& summary) {
  m.def(
      name,
      [declare, name = std::string(name)](const py::args& args, const py::kwargs& kwargs) {
        return to_python(run(declare, name, args, kwargs));
      },
      docstring(declare, summary).c_str());
}

}  // namespace

PYBIND11_MODULE(cordem, m) {
  m.doc() = "cordem: DEM calibration of the coefficient of restitution of irregular grains (docs/python.md)";
  m.attr("__version__") = cordem::kVersion;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const cordem::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  def_json_command(m, "collide", cordem::cli::declare_collide,
                   "collide(angle=..., velocity=..., **flags): the paper's collision test, as `cordem collide --json`.");
  def_json_command(m, "grain", cordem::cli::declare_grain, "grain(**flags): the grain's mass properties, as `cordem grain --json`.");
  def_json_command(m, "analyze", cordem::cli::declare_analyze,
                   "analyze(path, ..., format='cordem', **flags): the recorded collisions' CORs, as `cordem analyze --json`.");
  def_json_command(m, "calibrate", cordem::cli::declare_calibrate,
                   "calibrate(out=..., **flags): runs the campaign into `out` as `cordem calibrate` does and returns "
                   "its summary.json.");
  m.def(
      "simulate",
      [](const py::args& args, const py::kwargs& kwargs) {
        const nlohmann::json summary = run(cordem::cli::declare_simulate, "simulate", args, kwargs);
        py::dict result;
        result["summary"] = to_python(summary);
        const std::filesystem::path out = py::str(kwargs["out"]).cast<std::string>();
        for (const std::string series : {"bodies", "contacts"}) {
          const auto& written = summary["time_series"];
          const bool recorded = std::find(written.begin(), written.end(), series + ".csv") != written.end();
          result[series.c_str()] = recorded ? py::object(columns(out / (series + ".csv"))) : py::object(py::none());
        }
        return result;
      },
      docstring(cordem::cli::declare_simulate,
                "simulate(scene, out=..., set=[...], **flags): runs a scene as `cordem simulate` does and returns "
                "{'summary': summary.json, 'bodies': {column: numpy array}, 'contacts': {column: numpy array}} "
                "(None for a series the scene does not record).")
          .c_str());
}
