// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Fuzz target: a cordem collision export folder (body_properties.csv, bodies.csv, contacts.csv, in that order in the
// input, separated by kFileSeparator), read and analysed as `cordem analyze` does.
#include "analysis/collision_analysis.hpp"
#include "analysis/export_record.hpp"
#include "fuzz_support.hpp"
#include "io/cordem_export.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const cordem::fuzz::ScratchFolder folder;
  const auto files = cordem::fuzz::split_files(data, size, 3);
  folder.reset({{"body_properties.csv", files[0]}, {"bodies.csv", files[1]}, {"contacts.csv", files[2]}});
  cordem::fuzz::expect_accept_or_input_error([&] {
    const cordem::io::ExportData export_data = cordem::io::read_cordem_export(folder.path());
    for (const auto& record : cordem::analysis::records_from_export(export_data))
      cordem::analysis::analyze_collisions(record);
  });
  return 0;
}
