// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The registry the subcommands add themselves to, outside main.cpp so the Python module links the commands too.
#include "cli/command_registry.hpp"

namespace cordem::cli {
std::vector<CommandSetup>& command_registry() {
  static std::vector<CommandSetup> registry;
  return registry;
}
}  // namespace cordem::cli
