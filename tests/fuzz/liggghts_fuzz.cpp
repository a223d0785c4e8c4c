// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Fuzz target: a LIGGGHTS run, the input script followed by the dumps it may name (atoms.dump, contacts.dump,
// bodies.dump), separated by kFileSeparator; read and analysed as `cordem analyze --format liggghts` does.
#include "analysis/collision_analysis.hpp"
#include "analysis/export_record.hpp"
#include "fuzz_support.hpp"
#include "io/liggghts_dump.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const cordem::fuzz::ScratchFolder folder;
  const auto files = cordem::fuzz::split_files(data, size, 4);
  folder.reset({{"in.run", files[0]}, {"atoms.dump", files[1]}, {"contacts.dump", files[2]}, {"bodies.dump", files[3]}});
  cordem::fuzz::expect_accept_or_input_error([&] {
    const cordem::io::ExportData export_data = cordem::io::read_liggghts_run(folder.path() / "in.run");
    for (const auto& record : cordem::analysis::records_from_export(export_data))
      cordem::analysis::analyze_collisions(record);
  });
  return 0;
}
