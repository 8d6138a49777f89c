#pragma once
// Writes a sample through the retry rule of common/write_retry.hpp, logging what it did.
#include <chrono>
#include <thread>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <spdlog/logger.h>

#include "common/dds/node_loop.hpp"
#include "common/write_retry.hpp"

namespace hfc::dds {

template <typename Sample>
bool write(eprosima::fastdds::dds::DataWriter* writer, Sample& sample, spdlog::logger& log, const WriteRetry& rule = {}) {
  const WriteOutcome o = write_with_retry([&] { return writer->write(&sample); },
                                          [](Seconds s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); },
                                          monotonic_now, rule);
  const std::string& topic = writer->get_topic()->get_name();
  if (!o.written) {
    log.error("{}: DDS write failed {} times in {:.2f} s; sample lost", topic, o.attempts, o.elapsed);
    return false;
  }
  if (o.attempts > 1) log.debug("{}: written at attempt {}", topic, o.attempts);
  if (o.blocked) log.warn("{}: the write blocked for {:.2f} s", topic, o.elapsed);
  return true;
}

}  // namespace hfc::dds
