#include "ResultUploader.h"

#include "OrthancApi.h"

#include <vector>

namespace disc
{
  namespace
  {
    class Upload
    {
    public:
      ~Upload()
      {
        if (!committed_)
        {
          for (const std::string& id : stored_)
          {
            if (!RestDelete("/instances/" + id))
            {
              LogError("cannot remove the partial result instance " + id);
            }
          }
        }
      }

      // Returns the parent series of the stored instance.
      std::string Store(const DicomInstance& instance, std::string* instanceId = nullptr)
      {
        const Json::Value answer = RestPostJson("/instances", instance.bytes);
        // AlreadyStored would mean a UID collision with an existing object: never ours to keep.
        if (answer["Status"].asString() != "Success")
        {
          throw Exception(ErrorKind::Server, "Orthanc did not store the result instance " +
                          instance.sopInstanceUid + " (" +
                          answer["Status"].asString() + ")");
        }
        stored_.push_back(answer["ID"].asString());
        if (instanceId != nullptr)
        {
          *instanceId = answer["ID"].asString();
        }
        return answer["ParentSeries"].asString();
      }

      void Commit()
      {
        committed_ = true;
      }

    private:
      std::vector<std::string> stored_;
      bool committed_ = false;
    };
  }

  UploadedResults UploadResults(const DicomOutputs& output)
  {
    UploadedResults results;
    Upload upload;
    for (const DicomInstance& slice : output.correctedCbct)
    {
      results.correctedSeries = upload.Store(slice);
    }
    results.registrationSeries = upload.Store(output.registration, &results.registrationInstance);
    if (output.structureSet)
    {
      std::string id;
      results.structureSetSeries = upload.Store(*output.structureSet, &id);
      results.structureSetInstance = id;
    }
    upload.Commit();
    return results;
  }
}
