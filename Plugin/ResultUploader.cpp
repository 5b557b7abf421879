#include "ResultUploader.h"

#include "OrthancApi.h"

#include <algorithm>

namespace disc
{
  PendingUpload::PendingUpload(IResultStore& store, Json::Value pendingMark) :
    store_(store),
    mark_(std::move(pendingMark))
  {
    mark_["State"] = "pending";
  }

  std::string PendingUpload::StoreInstance(const DicomInstance& instance, std::string* instanceId)
  {
    const Json::Value answer = RestPostJson("/instances", instance.bytes);
    // AlreadyStored would mean a UID collision with an existing object: never ours to keep.
    if (answer["Status"].asString() != "Success")
    {
      throw Exception(ErrorKind::Server, "Orthanc did not store the result instance " + instance.sopInstanceUid +
                                           " (" + answer["Status"].asString() + ")");
    }
    const std::string series = answer["ParentSeries"].asString();
    if (std::find(series_.begin(), series_.end(), series) == series_.end())
    {
      series_.push_back(series);
      if (!store_.SetSeriesMetadata(series, kOutputMarkMetadata, WriteJson(mark_, false)))
      {
        throw Exception(ErrorKind::Server, "cannot mark the output series " + series + " as pending");
      }
    }
    if (instanceId != nullptr)
    {
      *instanceId = answer["ID"].asString();
    }
    return series;
  }

  UploadedResults PendingUpload::Store(const DicomOutputs& outputs, const std::atomic<bool>& cancel)
  {
    auto checkCancel = [&] {
      if (cancel.load())
      {
        throw Exception(ErrorKind::Cancelled, "Cancelled while storing the results");
      }
    };
    UploadedResults results;
    for (const DicomInstance& slice : outputs.correctedCbct)
    {
      checkCancel();
      results.correctedSeries = StoreInstance(slice, nullptr);
    }
    checkCancel();
    results.registrationSeries = StoreInstance(outputs.registration, &results.registrationInstance);
    if (outputs.structureSet)
    {
      checkCancel();
      std::string id;
      results.structureSetSeries = StoreInstance(*outputs.structureSet, &id);
      results.structureSetInstance = id;
    }
    return results;
  }

  void PendingUpload::MarkCommitted()
  {
    Json::Value committed = mark_;
    committed["State"] = "committed";
    for (const std::string& series : series_)
    {
      if (!store_.SetSeriesMetadata(series, kOutputMarkMetadata, WriteJson(committed, false)))
      {
        LogWarning("cannot mark the output series " + series + " as committed (start-up will)");
      }
    }
  }

  void PendingUpload::Discard()
  {
    for (const std::string& series : series_)
    {
      if (!store_.DeleteSeries(series))
      {
        LogError("cannot remove the partial output series " + series + " (start-up will)");
      }
    }
    series_.clear();
  }
}
