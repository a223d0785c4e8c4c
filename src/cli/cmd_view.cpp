// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// `cordem view DIR [--out FILE]`: a run folder as one HTML page that plays it in 3D (docs/view.md).
#include "cli/command_registry.hpp"
#include "core/atomic_file.hpp"
#include "view/page.hpp"

#include <fmt/format.h>

#include <cstdio>

namespace cordem::cli {
namespace {

struct ViewOptions {
  std::string dir;
  std::string out;  // default DIR/view.html
  bool quiet = false;
};

void run_view(const ViewOptions& o) {
  const nlohmann::json run = view::read_run(o.dir);
  const std::filesystem::path out = o.out.empty() ? std::filesystem::path(o.dir) / "view.html" : std::filesystem::path(o.out);
  write_file_atomic(out, view::page_html(run));
  if (!o.quiet)
    std::printf("%s\n", fmt::format("{} frames of {} bodies -> {}", run["times"].size(), run["bodies"].size(), out.string()).c_str());
}

const RegisterCommand reg{[](CLI::App& app) {
  auto o = std::make_shared<ViewOptions>();
  CLI::App* cmd = app.add_subcommand("view", "Write one HTML page that plays a collide --out or simulate --out folder in 3D");
  cmd->add_option("dir", o->dir, "A collide --out or simulate --out folder")->required();
  cmd->add_option("--out", o->out, "HTML file to write (default: DIR/view.html)");
  cmd->add_flag("--quiet", o->quiet, "Print nothing on success");
  cmd->callback([o] { run_view(*o); });
}};

}  // namespace
}  // namespace cordem::cli
