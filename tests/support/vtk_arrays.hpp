// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Test helper: reads numbers back out of cordem's ASCII VTK files (no XML library needed for the few tags they use).
#pragma once

#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace cordem::testing {

// The numbers inside the first <DataArray ...> whose opening tag contains `attribute`.
inline std::vector<double> data_array(const std::string& xml, const std::string& attribute) {
  std::size_t pos = 0;
  for (;;) {
    pos = xml.find("<DataArray", pos);
    if (pos == std::string::npos) return {};
    const std::size_t close = xml.find('>', pos);
    if (xml.substr(pos, close - pos).find(attribute) != std::string::npos) {
      const std::size_t end = xml.find("</DataArray>", close);
      std::istringstream in(xml.substr(close + 1, end - close - 1));
      std::vector<double> out;
      double v;
      while (in >> v) out.push_back(v);
      return out;
    }
    pos = close;
  }
}

// Every opening tag is closed in order (a small well-formedness check, no attributes parsed).
inline bool tags_balance(const std::string& xml) {
  std::vector<std::string> stack;
  const std::regex tag(R"(<(/?)([A-Za-z]+)[^>]*?(/?)>)");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), tag); it != std::sregex_iterator(); ++it) {
    const auto& m = *it;
    if (m[3] == "/") continue;  // self-closing
    if (m[1] == "/") {
      if (stack.empty() || stack.back() != m[2]) return false;
      stack.pop_back();
    } else {
      stack.push_back(m[2]);
    }
  }
  return stack.empty();
}

}  // namespace cordem::testing
