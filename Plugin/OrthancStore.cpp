#include "OrthancStore.h"

#include "OrthancApi.h"

namespace disc
{
  namespace
  {
    // DICOM pads values with spaces or NULs.
    std::string Trim(const std::string& text)
    {
      const size_t end = text.find_last_not_of(std::string(" \0\r\n", 4));
      const size_t begin = text.find_first_not_of(' ');
      return end == std::string::npos || begin == std::string::npos ? std::string() : text.substr(begin, end - begin + 1);
    }

    std::string Tag(const Json::Value& tags, const char* name)
    {
      return tags.isMember(name) && tags[name].isString() ? Trim(tags[name].asString()) : std::string();
    }

    // A leaf value of an instance, e.g. "3006-0008"; empty when absent.
    std::string Content(const std::string& instanceId, const std::string& path)
    {
      std::string value;
      return RestGetIfExists(value, "/instances/" + instanceId + "/content/" + path) ? Trim(value) : std::string();
    }

    std::string MetadataUri(const std::string& seriesId, int index)
    {
      return "/series/" + seriesId + "/metadata/" + std::to_string(index);
    }

    // Item indices of a sequence at `path` (empty when absent).
    Json::Value Items(const std::string& instanceId, const std::string& path)
    {
      Json::Value items;
      return RestGetJsonIfExists(items, "/instances/" + instanceId + "/content/" + path) && items.isArray()
               ? items : Json::Value(Json::arrayValue);
    }
  }

  bool OrthancStore::FillSeries(StoredSeries& info, const Json::Value& series)
  {
    const Json::Value& tags = series["MainDicomTags"];
    info.id = series["ID"].asString();
    info.studyId = series["ParentStudy"].asString();
    info.modality = Tag(tags, "Modality");
    info.seriesInstanceUid = Tag(tags, "SeriesInstanceUID");
    info.seriesDescription = Tag(tags, "SeriesDescription");
    info.manufacturer = Tag(tags, "Manufacturer");
    info.stationName = Tag(tags, "StationName");
    info.instances.clear();
    for (const Json::Value& id : series["Instances"])
    {
      info.instances.push_back(id.asString());
    }

    Json::Value study;
    if (!RestGetJsonIfExists(study, "/studies/" + info.studyId))
    {
      return false;  // deleted meanwhile
    }
    info.patientId = study["ParentPatient"].asString();
    info.dicomPatientId = Tag(study["PatientMainDicomTags"], "PatientID");
    info.patientName = Tag(study["PatientMainDicomTags"], "PatientName");
    const std::string date = Tag(tags, "SeriesDate");
    info.dateTime = date.empty() ? Tag(study["MainDicomTags"], "StudyDate") + Tag(study["MainDicomTags"], "StudyTime")
                                 : date + Tag(tags, "SeriesTime");

    // Image-level attributes matter for CT series only (an RTSTRUCT's tags can be megabytes).
    Json::Value first;
    if (info.modality == "CT" && !info.instances.empty() && RestGetJsonIfExists(first, "/instances/" + info.instances.front() + "/simplified-tags"))
    {
      info.imageType = Tag(first, "ImageType");
      info.frameOfReferenceUid = Tag(first, "FrameOfReferenceUID");
      info.contributingManufacturers.clear();
      const Json::Value& equipment = first["ContributingEquipmentSequence"];
      for (Json::ArrayIndex i = 0; equipment.isArray() && i < equipment.size(); i++)
      {
        info.contributingManufacturers.push_back(Tag(equipment[i], "Manufacturer"));
      }
      std::string mark;
      info.hasOutputMark = RestGetIfExists(mark, MetadataUri(info.id, kOutputMarkMetadata));
    }
    return true;
  }

  bool OrthancStore::LookupSeries(StoredSeries& info, const std::string& seriesId)
  {
    Json::Value series;
    return RestGetJsonIfExists(series, "/series/" + seriesId) && series["Type"].asString() == "Series" &&
           FillSeries(info, series);
  }

  bool OrthancStore::LookupStructureSet(StoredStructureSet& info, const std::string& instanceId)
  {
    Json::Value instance;
    if (!RestGetJsonIfExists(instance, "/instances/" + instanceId) || instance["Type"].asString() != "Instance")
    {
      return false;
    }
    StoredSeries series;
    if (!LookupSeries(series, instance["ParentSeries"].asString()) || series.modality != "RTSTRUCT")
    {
      return false;
    }
    info.instanceId = instanceId;
    info.seriesId = series.id;
    info.patientId = series.patientId;
    const std::string date = Content(instanceId, "3006-0008");
    info.dateTime = date.empty() ? series.dateTime : date + Content(instanceId, "3006-0009");

    // Referenced Frame of Reference > RT Referenced Study > RT Referenced Series > Series UID.
    info.referencedSeriesUids.clear();
    for (const Json::Value& f : Items(instanceId, "3006-0010"))
    {
      const std::string frame = "3006-0010/" + f.asString() + "/3006-0012";
      for (const Json::Value& s : Items(instanceId, frame))
      {
        const std::string study = frame + "/" + s.asString() + "/3006-0014";
        for (const Json::Value& r : Items(instanceId, study))
        {
          const std::string uid = Content(instanceId, study + "/" + r.asString() + "/0020-000e");
          if (!uid.empty())
          {
            info.referencedSeriesUids.push_back(uid);
          }
        }
      }
    }
    return true;
  }

  std::vector<StoredSeries> OrthancStore::ListPatientSeries(const std::string& patientId)
  {
    std::vector<StoredSeries> result;
    Json::Value list;
    if (RestGetJsonIfExists(list, "/patients/" + patientId + "/series") && list.isArray())
    {
      for (const Json::Value& series : list)
      {
        StoredSeries info;
        if (FillSeries(info, series))
        {
          result.push_back(std::move(info));
        }
      }
    }
    return result;
  }

  std::vector<StoredStructureSet> OrthancStore::ListPatientStructureSets(const std::string& patientId)
  {
    std::vector<StoredStructureSet> result;
    Json::Value list;
    if (RestGetJsonIfExists(list, "/patients/" + patientId + "/series") && list.isArray())
    {
      for (const Json::Value& series : list)
      {
        if (Tag(series["MainDicomTags"], "Modality") != "RTSTRUCT")
        {
          continue;
        }
        for (const Json::Value& id : series["Instances"])
        {
          StoredStructureSet info;
          if (LookupStructureSet(info, id.asString()))
          {
            result.push_back(std::move(info));
          }
        }
      }
    }
    return result;
  }

  namespace
  {
    // An If-Match that names no revision Orthanc ever gives to a value the plugin writes (the
    // MD5 of the empty string; the plugin never writes an empty value): a write with it only
    // creates, and loses to a writer that created the metadata first.
    const char* const kOnlyIfAbsent = "\"0-d41d8cd98f00b204e9800998ecf8427e\"";

    WriteResult ToWriteResult(uint16_t status, const std::string& uri)
    {
      if (status == 200)
      {
        return WriteResult::Written;
      }
      if (status == 409 || status == 412)
      {
        return WriteResult::Conflict;
      }
      if (status == 404)
      {
        return WriteResult::Gone;
      }
      throw Exception(ErrorKind::Server, uri + " answered HTTP " + std::to_string(status));
    }
  }

  bool OrthancStore::ReadSeriesMetadata(std::string& value, std::string& revision, const std::string& seriesId, int index)
  {
    const RestAnswer answer = RestCall(OrthancPluginHttpMethod_Get, MetadataUri(seriesId, index), "", "");
    if (answer.status != 200)
    {
      return false;
    }
    value = answer.body;
    revision = answer.etag;
    return true;
  }

  WriteResult OrthancStore::WriteSeriesMetadata(const std::string& seriesId, int index, const std::string& value,
                                                const std::string& revision)
  {
    const std::string uri = MetadataUri(seriesId, index);
    return ToWriteResult(RestCall(OrthancPluginHttpMethod_Put, uri, value, revision.empty() ? kOnlyIfAbsent : revision).status,
                         uri);
  }

  WriteResult OrthancStore::DeleteSeriesMetadataAt(const std::string& seriesId, int index, const std::string& revision)
  {
    const std::string uri = MetadataUri(seriesId, index);
    return ToWriteResult(RestCall(OrthancPluginHttpMethod_Delete, uri, "", revision).status, uri);
  }

  bool OrthancStore::DeleteSeries(const std::string& seriesId)
  {
    return RestDelete("/series/" + seriesId);
  }

  std::vector<std::string> OrthancStore::FindSeriesByUid(const std::string& uid)
  {
    std::vector<std::string> found;
    for (const Json::Value& match : RestPostJson("/tools/lookup", uid))
    {
      Json::Value instance;
      if (match["Type"].asString() == "Series")
      {
        found.push_back(match["ID"].asString());
      }
      else if (match["Type"].asString() == "Instance" &&
               RestGetJsonIfExists(instance, "/instances/" + match["ID"].asString()))
      {
        found.push_back(instance["ParentSeries"].asString());
      }
    }
    return found;
  }

  std::vector<std::string> OrthancStore::ListAllSeries()
  {
    std::vector<std::string> ids;
    Json::Value list;
    if (RestGetJsonIfExists(list, "/series") && list.isArray())
    {
      for (const Json::Value& id : list)
      {
        ids.push_back(id.asString());
      }
    }
    return ids;
  }
}
