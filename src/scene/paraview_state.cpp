// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The state holds only the proxies and properties that differ from ParaView's defaults (ParaView fills in the rest
// when it loads a state), so it stays small and loads in ParaView 5.11 and later. Written by hand like the VTK files:
// linking ParaView to write a state would make it a build dependency.
#include "scene/paraview_state.hpp"

#include "core/atomic_file.hpp"
#include "io/csv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <vector>

namespace cordem::scene {

namespace {

class StateWriter {
 public:
  int next_id() { return id_++; }

  // A property of proxy `proxy` with plain elements.
  static std::string elements(int proxy, const std::string& name, const std::vector<std::string>& values) {
    std::string s = fmt::format("      <Property name=\"{}\" id=\"{}.{}\" number_of_elements=\"{}\">\n", name, proxy,
                                name, values.size());
    for (std::size_t i = 0; i < values.size(); ++i)
      s += fmt::format("        <Element index=\"{}\" value=\"{}\"/>\n", i, values[i]);
    return s + "      </Property>\n";
  }
  static std::string numbers(int proxy, const std::string& name, const std::vector<double>& values) {
    std::vector<std::string> v;
    for (double x : values) v.push_back(io::format_double(x));
    return elements(proxy, name, v);
  }
  static std::string proxies(int proxy, const std::string& name, const std::vector<int>& ids, bool port = false) {
    std::string s = fmt::format("      <Property name=\"{}\" id=\"{}.{}\" number_of_elements=\"{}\">\n", name, proxy,
                                name, ids.size());
    for (int id : ids) s += fmt::format("        <Proxy value=\"{}\"{}/>\n", id, port ? " output_port=\"0\"" : "");
    return s + "      </Property>\n";
  }
  // An array selection (association 0 = points), as Glyph's ScaleArray and OrientationArray take it.
  static std::string point_array(int proxy, const std::string& name, const std::string& array) {
    return elements(proxy, name, {"0", "0", "0", "0", array});
  }

  void proxy(const std::string& group, const std::string& type, int id, const std::string& properties) {
    body_ += fmt::format("    <Proxy group=\"{}\" type=\"{}\" id=\"{}\" servers=\"{}\">\n{}    </Proxy>\n", group, type, id,
                         group == "sources" || group == "filters" ? 1 : (group == "animation" || group == "misc" ? 16 : 21),
                         properties);
  }
  void item(const std::string& collection, int id, const std::string& name) {
    collections_.push_back({collection, fmt::format("      <Item id=\"{}\" name=\"{}\"/>\n", id, name)});
  }

  std::string text() const {
    std::string s = "<ParaView>\n  <ServerManagerState version=\"5.11.0\">\n" + body_;
    std::vector<std::string> names;
    for (const auto& [name, line] : collections_)
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    for (const std::string& name : names) {
      s += fmt::format("    <ProxyCollection name=\"{}\">\n", name);
      for (const auto& [n, line] : collections_)
        if (n == name) s += line;
      s += "    </ProxyCollection>\n";
    }
    return s + "    <Links/>\n  </ServerManagerState>\n</ParaView>\n";
  }

 private:
  int id_ = 100;
  std::string body_;
  std::vector<std::pair<std::string, std::string>> collections_;
};

}  // namespace

void write_paraview_state(const std::filesystem::path& path, const ParaviewStateInputs& in) {
  StateWriter w;
  const int view = w.next_id(), timekeeper = w.next_id(), scene = w.next_id(), cue = w.next_id(), layout = w.next_id();
  std::vector<int> representations, time_sources;

  const auto reader = [&](const std::string& name, const std::string& type, const std::string& file) {
    const int id = w.next_id();
    w.proxy("sources", type, id, StateWriter::elements(id, "FileName", {file}));
    w.item("sources", id, name);
    time_sources.push_back(id);
    return id;
  };
  // Glyphs of every point (GlyphMode 0), of `shape` (SphereSource or ArrowSource), scaled by `scale` times
  // `scale_array` (its magnitude for a vector) and oriented along `orient`.
  const auto glyph = [&](const std::string& name, int input, const std::string& shape, const std::string& scale_array,
                         double scale, const std::string& orient) {
    const int id = w.next_id(), source = w.next_id();
    w.proxy("sources", shape, source, "");
    w.item(fmt::format("pq_helper_proxies.{}", id), source, "Source");
    const std::string props =
        StateWriter::elements(id, "GlyphMode", {"0"}) + StateWriter::proxies(id, "Input", {input}, true) +
        StateWriter::point_array(id, "OrientationArray", orient) +
        StateWriter::point_array(id, "ScaleArray", scale_array) + StateWriter::numbers(id, "ScaleFactor", {scale}) +
        fmt::format("      <Property name=\"Source\" id=\"{0}.Source\" number_of_elements=\"1\">\n"
                    "        <Proxy value=\"{1}\" output_port=\"0\"/>\n"
                    "        <Domain name=\"proxy_list\" id=\"{0}.Source.proxy_list\">\n"
                    "          <Proxy value=\"{1}\"/>\n        </Domain>\n      </Property>\n",
                    id, source);
    w.proxy("filters", "Glyph", id, props);
    w.item("sources", id, name);
    time_sources.push_back(id);
    return id;
  };
  const auto show = [&](int input, const Vec3& colour, double opacity, bool visible) {
    const int id = w.next_id();
    const std::vector<double> rgb{colour.x(), colour.y(), colour.z()};
    w.proxy("representations", "GeometryRepresentation", id,
            StateWriter::proxies(id, "Input", {input}, true) + StateWriter::elements(id, "Representation", {"Surface"}) +
                StateWriter::elements(id, "Visibility", {visible ? "1" : "0"}) +
                StateWriter::numbers(id, "AmbientColor", rgb) + StateWriter::numbers(id, "DiffuseColor", rgb) +
                StateWriter::elements(id, "ColorArrayName", {"", "", "", "0", ""}) +
                StateWriter::numbers(id, "Opacity", {opacity}));
    w.item("representations", id, fmt::format("GeometryRepresentation{}", representations.size() + 1));
    representations.push_back(id);
  };
  const double per_speed = in.largest_speed > 0 ? in.arrow_length / in.largest_speed : in.arrow_length;
  const double per_newton = in.largest_force > 0 ? in.arrow_length / in.largest_force : in.arrow_length;

  const int spheres = reader("spheres", "PVDReader", "frames.pvd");
  // The glyph sphere has radius 0.5: scale factor 2 draws each sphere at its own radius.
  show(glyph("spheres (radius)", spheres, "SphereSource", "radius", 2.0, "No orientation array"), Vec3(0.85, 0.6, 0.25),
       1.0, true);
  show(glyph("sphere velocity", spheres, "ArrowSource", "velocity", per_speed, "velocity"), Vec3(0.2, 0.4, 0.9), 1.0,
       false);
  const int bodies = reader("bodies", "PVDReader", "bodies.pvd");
  show(glyph("body velocity", bodies, "ArrowSource", "velocity", per_speed, "velocity"), Vec3(0.2, 0.4, 0.9), 1.0, true);
  const int contacts = reader("contacts", "PVDReader", "contacts.pvd");
  show(glyph("contact force", contacts, "ArrowSource", "force", per_newton, "force"), Vec3(0.85, 0.1, 0.1), 1.0, true);
  if (!in.walls.empty()) show(reader("walls", "XMLMultiBlockDataReader", in.walls), Vec3(0.7, 0.7, 0.75), 0.5, true);

  const Vec3& c = in.centre;
  w.proxy("views", "RenderView", view,
          StateWriter::proxies(view, "Representations", representations) +
              StateWriter::numbers(view, "CameraFocalPoint", {c.x(), c.y(), c.z()}) +
              StateWriter::numbers(view, "CameraPosition", {c.x(), c.y() - 4.0 * in.half_extent, c.z()}) +
              StateWriter::numbers(view, "CameraViewUp", {0, 0, 1}) +
              StateWriter::numbers(view, "CenterOfRotation", {c.x(), c.y(), c.z()}) +
              StateWriter::numbers(view, "CameraParallelScale", {in.half_extent}));
  w.item("views", view, "RenderView1");
  w.proxy("misc", "TimeKeeper", timekeeper,
          StateWriter::proxies(timekeeper, "TimeSources", time_sources) +
              StateWriter::proxies(timekeeper, "Views", {view}) +
              fmt::format("      <Property name=\"SuppressedTimeSources\" id=\"{}.SuppressedTimeSources\" "
                          "number_of_elements=\"0\"/>\n",
                          timekeeper));
  w.item("timekeeper", timekeeper, "TimeKeeper1");
  // PlayMode 2 = Snap To TimeSteps: play the frames as written, not an interpolated sequence.
  w.proxy("animation", "AnimationScene", scene,
          StateWriter::numbers(scene, "AnimationTime", {in.first_time}) + StateWriter::proxies(scene, "Cues", {cue}) +
              StateWriter::numbers(scene, "StartTime", {in.first_time}) +
              StateWriter::numbers(scene, "EndTime", {in.last_time}) + StateWriter::elements(scene, "PlayMode", {"2"}) +
              StateWriter::proxies(scene, "TimeKeeper", {timekeeper}) +
              StateWriter::proxies(scene, "ViewModules", {view}));
  w.proxy("animation", "TimeAnimationCue", cue,
          StateWriter::elements(cue, "AnimatedPropertyName", {"Time"}) +
              StateWriter::proxies(cue, "AnimatedProxy", {timekeeper}) + StateWriter::elements(cue, "TimeMode", {"0"}));
  w.item("animation", scene, "AnimationScene1");
  w.item("animation", cue, "TimeAnimationCue1");
  w.proxy("misc", "ViewLayout", layout,
          fmt::format("      <Layout number_of_elements=\"1\">\n        <Item direction=\"0\" fraction=\"0.5\" "
                      "view=\"{}\"/>\n      </Layout>\n",
                      view));
  w.item("layouts", layout, "Layout #1");
  write_file_atomic(path, w.text());
}

}  // namespace cordem::scene
