#pragma once
// The agent's samples in the IDL types (idl/hfc.idl) and back: what AgentNode writes and reads, with no
// DDS entity in sight, so that every field's place is tested (tests/unit/agents/agent_messages_test.cpp).
#include <cstdint>

#include "agents/agent_lockstep.hpp"
#include "agents/uav_controller.hpp"
#include "idl/hfc.h"

namespace hfc::agents {

/// The diagnostics of step k, one entry of an AgentDiagnosticsBatch (the monitor's record of the step).
msg::AgentDiagnostics diagnostics_msg(std::int64_t k, const UavController::Output& out);

/// e into `m` (a sample kept and rewritten, so its fixed arrays are not reallocated).
void put_error(const ErrorSample& e, msg::VirtualError& m);
ErrorSample error_from_msg(const msg::VirtualError& m);

StateSample state_from_msg(const msg::UavState& m);

/// The agent's report, as AgentStatus carries it, signed with the agent's process id.
msg::AgentStatus status_msg(const AgentReport& r, int uav_id, std::int64_t pid);

msg::EdgeState to_msg(EdgeHealthState s);

}  // namespace hfc::agents
