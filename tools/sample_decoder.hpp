#pragma once
// The IDL samples of idl/hfc.idl as named fields with units (tools/sample_record.hpp), for `hfc_topic
// echo`.  Names are the IDL's, units its comments'.  The only code of the tool that reads generated
// types field by field.
#include <cstdint>
#include <optional>

#include "idl/hfc.h"
#include "tools/sample_record.hpp"

namespace hfc::tools {

Record decode(const msg::UavState& s);
Record decode(const msg::MotorCommand& s);
Record decode(const msg::VirtualError& s);
Record decode(const msg::AgentDiagnosticsBatch& s);
Record decode(const msg::PlantTelemetryBatch& s);
Record decode(const msg::AgentStatus& s);
Record decode(const msg::PlantStatus& s);
Record decode(const msg::UavStateBatch& s);
Record decode(const msg::MotorCommandBatch& s);

/// The control step a sample belongs to (the newest, for a telemetry batch); none for the topics with
/// several writers (diagnostics, agent status), whose samples do not step in one sequence, and for the
/// plant status, which repeats a step while it waits.
std::optional<std::int64_t> step_of(const msg::UavState& s);
std::optional<std::int64_t> step_of(const msg::MotorCommand& s);
std::optional<std::int64_t> step_of(const msg::VirtualError& s);
std::optional<std::int64_t> step_of(const msg::AgentDiagnosticsBatch& s);
std::optional<std::int64_t> step_of(const msg::PlantTelemetryBatch& s);
std::optional<std::int64_t> step_of(const msg::AgentStatus& s);
std::optional<std::int64_t> step_of(const msg::PlantStatus& s);
/// The newest step of a state batch (one writer, the plant); none for command batches (one writer per
/// agent process).
std::optional<std::int64_t> step_of(const msg::UavStateBatch& s);
std::optional<std::int64_t> step_of(const msg::MotorCommandBatch& s);

}  // namespace hfc::tools
