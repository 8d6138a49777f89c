#pragma once
// Takes every available sample of a reader in batches.
//
// DataReader::take_next_sample scans the reader's history from its start on every call, so draining a
// backlog of n samples one by one costs O(n^2): measured here, a monitor that resumed after a 25 s stop
// with about 50,000 diagnostics queued spun at 100 % CPU for minutes and stalled the lockstep behind
// it.  One take() of up to kBatch samples scans once.
#include <vector>

#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

namespace hfc::dds {

/// Appends the valid samples of every available change of `reader` to `out`; returns how many.
template <typename Sample>
std::size_t take_all(eprosima::fastdds::dds::DataReader* reader, std::vector<Sample>& out) {
  constexpr int32_t kBatch = 4096;
  std::size_t taken = 0;
  eprosima::fastdds::dds::LoanableSequence<Sample> data;
  eprosima::fastdds::dds::SampleInfoSeq infos;
  while (reader->take(data, infos, kBatch) == ReturnCode_t::RETCODE_OK) {
    for (eprosima::fastdds::dds::LoanableCollection::size_type i = 0; i < data.length(); ++i)
      if (infos[i].valid_data) {
        out.push_back(data[i]);
        ++taken;
      }
    reader->return_loan(data, infos);
  }
  return taken;
}

}  // namespace hfc::dds
