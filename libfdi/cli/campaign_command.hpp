#pragma once

#include <string>

namespace fdi::cli {

/// `fdi evaluate --campaign` and the options that go with it.
struct CampaignOptions {
  std::string file;  ///< The campaign (YAML).
  std::string rows;  ///< Default: <campaign name>.rows.csv in the current folder.
  int jobs = 0;      ///< 0: one per core.
  bool report_only = false;
  std::string plots;  ///< Draw the ROC and sensitivity figures here.
  bool json = false;
};

/// Runs the campaign's runs that its rows file lacks, in parallel, one CSV row each
/// (resumable), then prints the figures made from the rows.
/// @return kExitOk when every run has its row, kExitFailure otherwise.
/// @throws fdi::InvalidArgument for a bad campaign or rows file.
int RunCampaign(const CampaignOptions& o);

}  // namespace fdi::cli
