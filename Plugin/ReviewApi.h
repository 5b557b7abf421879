#pragma once
// The review station's REST routes (the page is WebApp.h):
//   GET  /disc/review                 the registrations with what the list shows: patient name
//                                     and ID, CBCT date and description, CT description, seconds,
//                                     device and the decision
//   GET  /disc/review/{reg}           one registration: its record, decision, the slice counts
//                                     and pixel sizes of both grids, structures, field summary
//   GET  /disc/review/{reg}/slice     one view's slice as PNG (?view= plane= index= window=
//                                     level= tile= blend= range= step=, see ReviewViews.h)
//   POST /disc/review/{reg}/decision  {"Decision": "approved" | "rejected", "Comment"} -> stored
// {reg} is the Orthanc ID of the registration's REG instance (the job content's "Registration").
#include <orthanc/OrthancCPlugin.h>

#include <string>

namespace disc
{
  void RegisterReviewRoutes(OrthancPluginContext* context);

  // Builds the review volumes of a registration just committed on the review's own background
  // thread, so that its first review does not wait for the download, decoding and resampling.
  // Never blocks; failures are logged. Stopped (the warm-up running finishes) by StopReviewWarmUp.
  void WarmUpReview(const std::string& registration);
  void StopReviewWarmUp();
}
