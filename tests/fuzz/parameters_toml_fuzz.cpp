// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Fuzz target: the campaign's parameters TOML (calibrate::validate_parameters, as `cordem calibrate --params`).
#include "calibrate/inputs.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const cordem::calibrate::InputFile file{"parameters.toml", std::string(reinterpret_cast<const char*>(data), size), ""};
  cordem::fuzz::expect_accept_or_input_error([&] { cordem::calibrate::validate_parameters(file); });
  return 0;
}
