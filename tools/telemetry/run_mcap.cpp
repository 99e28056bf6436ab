#include "tools/telemetry/run_mcap.hpp"

#include <utility>

namespace capstep::telemetry {

RunMcap::RunMcap(const std::filesystem::path& path, std::vector<std::string> joint_names,
                 const StringMap& run_info, McapWriterOptions options)
    : writer_(path, std::move(options)), sink_(writer_), messages_(std::move(joint_names), sink_) {
  const auto& specs = run_channels();
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const std::uint16_t schema =
        writer_.add_schema(specs[i].schema_name, "jsonschema", specs[i].schema);
    sink_.ids[i] = writer_.add_channel(schema, specs[i].topic, "json");
  }
  writer_.add_metadata("capstep_run", run_info);
}

}  // namespace capstep::telemetry
