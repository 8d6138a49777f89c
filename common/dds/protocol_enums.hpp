#pragma once
// The protocol's enums (common/lockstep_protocol.hpp) and their IDL twins (idl/hfc.idl), converted in
// one place for every node; and the protocol's log levels as spdlog's.
#include <spdlog/common.h>

#include "common/lockstep_protocol.hpp"
#include "idl/hfc.h"

namespace hfc::dds {

inline spdlog::level::level_enum spdlog_level(LogLevel l) {
  switch (l) {
    case LogLevel::kDebug: return spdlog::level::debug;
    case LogLevel::kInfo: return spdlog::level::info;
    case LogLevel::kWarn: return spdlog::level::warn;
    case LogLevel::kError: return spdlog::level::err;
  }
  return spdlog::level::info;
}

inline msg::AgentPhase to_msg(AgentPhase p) {
  switch (p) {
    case AgentPhase::kStarting: return msg::AgentPhase::AGENT_STARTING;
    case AgentPhase::kReady: return msg::AgentPhase::AGENT_READY;
    case AgentPhase::kRunning: return msg::AgentPhase::AGENT_RUNNING;
    case AgentPhase::kDone: return msg::AgentPhase::AGENT_DONE;
    case AgentPhase::kFailed: return msg::AgentPhase::AGENT_FAILED;
    case AgentPhase::kDiverged: return msg::AgentPhase::AGENT_DIVERGED;
  }
  return msg::AgentPhase::AGENT_FAILED;
}

inline AgentPhase from_msg(msg::AgentPhase p) {
  switch (p) {
    case msg::AgentPhase::AGENT_STARTING: return AgentPhase::kStarting;
    case msg::AgentPhase::AGENT_READY: return AgentPhase::kReady;
    case msg::AgentPhase::AGENT_RUNNING: return AgentPhase::kRunning;
    case msg::AgentPhase::AGENT_DONE: return AgentPhase::kDone;
    case msg::AgentPhase::AGENT_FAILED: return AgentPhase::kFailed;
    case msg::AgentPhase::AGENT_DIVERGED: return AgentPhase::kDiverged;
  }
  return AgentPhase::kFailed;
}

inline msg::PlantPhase to_msg(PlantPhase p) {
  switch (p) {
    case PlantPhase::kWaiting: return msg::PlantPhase::PLANT_WAITING;
    case PlantPhase::kRunning: return msg::PlantPhase::PLANT_RUNNING;
    case PlantPhase::kDone: return msg::PlantPhase::PLANT_DONE;
    case PlantPhase::kFailed: return msg::PlantPhase::PLANT_FAILED;
  }
  return msg::PlantPhase::PLANT_FAILED;
}

inline PlantPhase from_msg(msg::PlantPhase p) {
  switch (p) {
    case msg::PlantPhase::PLANT_WAITING: return PlantPhase::kWaiting;
    case msg::PlantPhase::PLANT_RUNNING: return PlantPhase::kRunning;
    case msg::PlantPhase::PLANT_DONE: return PlantPhase::kDone;
    case msg::PlantPhase::PLANT_FAILED: return PlantPhase::kFailed;
  }
  return PlantPhase::kFailed;
}

}  // namespace hfc::dds
