#pragma once
// Takes every available sample of a reader in batches.
//
// DataReader::take_next_sample scans the reader's history from its start on every call, so draining a
// backlog of n samples one by one costs O(n^2): measured here, a monitor that resumed after a 25 s stop
// with about 50,000 diagnostics queued spun at 100 % CPU for minutes and stalled the lockstep behind
// it.  One take() of up to kBatch samples scans once.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

namespace hfc::dds {

/// Who wrote a sample: a hash (FNV-1a) of its writer's GUID, to tell the writers of one topic apart.
inline std::uint64_t writer_of(const eprosima::fastdds::dds::SampleInfo& info) {
  const auto& guid = info.sample_identity.writer_guid();
  std::uint64_t h = 14695981039346656037ull;
  auto mix = [&h](const unsigned char* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  };
  mix(guid.guidPrefix.value, sizeof guid.guidPrefix.value);
  mix(guid.entityId.value, sizeof guid.entityId.value);
  return h;
}

/// Appends the valid samples of every available change of `reader` to `out`, and with `writers` each
/// one's writer_of() to it; returns how many.
template <typename Sample>
std::size_t take_all(eprosima::fastdds::dds::DataReader* reader, std::vector<Sample>& out,
                     std::vector<std::uint64_t>* writers = nullptr) {
  constexpr int32_t kBatch = 4096;
  std::size_t taken = 0;
  eprosima::fastdds::dds::LoanableSequence<Sample> data;
  eprosima::fastdds::dds::SampleInfoSeq infos;
  while (reader->take(data, infos, kBatch) == ReturnCode_t::RETCODE_OK) {
    for (eprosima::fastdds::dds::LoanableCollection::size_type i = 0; i < data.length(); ++i)
      if (infos[i].valid_data) {
        out.push_back(data[i]);
        if (writers) writers->push_back(writer_of(infos[i]));
        ++taken;
      }
    reader->return_loan(data, infos);
  }
  return taken;
}

}  // namespace hfc::dds
