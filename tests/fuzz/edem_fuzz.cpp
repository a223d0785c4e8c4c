// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Fuzz target: an EDEM export, the TOML column map followed by particles.csv and contacts.csv, separated by
// kFileSeparator; read and analysed as `cordem analyze --format edem --map` does.
#include "analysis/collision_analysis.hpp"
#include "analysis/export_record.hpp"
#include "fuzz_support.hpp"
#include "io/edem_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const cordem::fuzz::ScratchFolder folder;
  const auto files = cordem::fuzz::split_files(data, size, 3);
  folder.reset({{"map.toml", files[0]}, {"particles.csv", files[1]}, {"contacts.csv", files[2]}});
  cordem::fuzz::expect_accept_or_input_error([&] {
    const cordem::io::EdemColumnMap map = cordem::io::parse_edem_map(folder.path() / "map.toml");
    const cordem::io::ExportData export_data = cordem::io::read_edem_export(map, folder.path());
    for (const auto& record : cordem::analysis::records_from_export(export_data))
      cordem::analysis::analyze_collisions(record);
  });
  return 0;
}
