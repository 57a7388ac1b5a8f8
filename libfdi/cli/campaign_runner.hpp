#pragma once

#include "campaign_file.hpp"
#include "campaign_row.hpp"

namespace fdi::cli {

/// Simulates and diagnoses one run and scores it.
/// @throws fdi::InvalidArgument for a scenario the run cannot be made of.
CampaignRow RunCampaignRun(const Campaign& campaign, const CampaignRun& run);

}  // namespace fdi::cli
