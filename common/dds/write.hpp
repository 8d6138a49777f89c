#pragma once
// Writes a sample, retrying when DataWriter::write returns false.
//
// Measured here with Fast DDS 2.9.1 under load (8 processes on 2 cores): about one write in 50,000
// returns false at once, with nothing logged, and the next attempt succeeds.  In lockstep a dropped
// write is a lost step, so every hfc writer goes through this.
#include <chrono>
#include <string>
#include <thread>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <spdlog/logger.h>

namespace hfc::dds {

template <typename Sample>
bool write(eprosima::fastdds::dds::DataWriter* writer, Sample& sample, spdlog::logger& log, int attempts = 20) {
  for (int attempt = 1; attempt <= attempts; ++attempt) {
    if (writer->write(&sample)) {
      if (attempt > 1) log.debug("{}: written at attempt {}", writer->get_topic()->get_name(), attempt);
      return true;
    }
    if (attempt > 2) std::this_thread::sleep_for(std::chrono::microseconds(100 << std::min(attempt, 10)));
  }
  log.error("{}: DDS write failed {} times; sample lost", writer->get_topic()->get_name(), attempts);
  return false;
}

}  // namespace hfc::dds
