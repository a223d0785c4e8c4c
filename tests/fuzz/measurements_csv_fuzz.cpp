// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Fuzz target: the campaign's measurements CSV (calibrate::parse_measurements, as `cordem calibrate --measurements`).
#include "calibrate/inputs.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const cordem::calibrate::InputFile file{"measurements.csv", std::string(reinterpret_cast<const char*>(data), size), ""};
  cordem::fuzz::expect_accept_or_input_error([&] { cordem::calibrate::parse_measurements(file); });
  return 0;
}
