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
  const auto start = std::chrono::steady_clock::now();
  for (int attempt = 1; attempt <= attempts; ++attempt) {
    if (writer->write(&sample)) {
      if (attempt > 1) log.debug("{}: written at attempt {}", writer->get_topic()->get_name(), attempt);
      // A RELIABLE writer blocks while its history is full of unacknowledged samples (KEEP_ALL): say so,
      // since in lockstep a blocked writer stalls every process that waits for this one.
      const double blocked = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (blocked > 0.2) log.warn("{}: the write blocked for {:.2f} s", writer->get_topic()->get_name(), blocked);
      return true;
    }
    if (attempt > 2) std::this_thread::sleep_for(std::chrono::microseconds(100 << std::min(attempt, 10)));
  }
  log.error("{}: DDS write failed {} times; sample lost", writer->get_topic()->get_name(), attempts);
  return false;
}

}  // namespace hfc::dds
