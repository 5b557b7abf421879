#pragma once
// The REST routes of the plugin (registered in Plugin.cpp through RestCallback):
//   POST /disc/register        {CT, CBCT, RTSTRUCT?, Parameters?, Synchronous?, Priority?, Force?}
//                              -> {"ID", "Path"} of the job, or its content when Synchronous
//                              (202 {"ID", "Path"} once DISC.SynchronousTimeout has passed,
//                              503 {"ID", "Path"} at once when Orthanc stops meanwhile)
//   GET  /disc/registrations   newest first; ?patient= (Orthanc ID or PatientID) ?cbct= (series)
//   GET  /disc/status          version, GPU, automatic processing, queue
//   GET  /series/{id}/disc     the registrations a series takes part in (CT, CBCT or output)
// (GET /disc/app, the review page, is in WebApp.h.)
#include "RestCallback.h"

namespace disc
{
  void PostRegister(const RestRequest& request);
  void GetRegistrations(const RestRequest& request);
  void GetStatus(const RestRequest& request);
  void GetSeriesRegistrations(const RestRequest& request);
}
