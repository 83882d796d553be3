// Flying many encounters on threads (common::ParallelFor), each finished row handed to the
// caller's thread.
#pragma once

#include <heliguard/campaign/campaign.h>

#include <functional>
#include <string>
#include <vector>

namespace heliguard::campaign {

/// Receives a finished row (FormatRow's text), on the thread that called FlyAll.
using RowSink = std::function<void(const std::string& row)>;
/// Hands rows flown elsewhere (other MPI ranks) to the sink; returns true once all of them are
/// done. Called on FlyAll's thread between batches.
using RemoteRows = std::function<bool(const RowSink& sink)>;

/// Flies encounters `indices` of `params` on `threads` (>= 1) threads, each row to `sink` as
/// it finishes (in any order), then waits for `remote` (if given) to be done. The first
/// encounter that throws stops the workers and is rethrown as std::runtime_error naming it; a
/// throwing sink stops them too and its exception leaves FlyAll. For a progress bar, count the
/// rows in the sink (common::Progress).
void FlyAll(const CampaignParams& params, const std::vector<long>& indices, int threads, const RowSink& sink,
            const RemoteRows& remote = {});

}  // namespace heliguard::campaign
