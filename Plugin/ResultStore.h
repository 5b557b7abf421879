#pragma once
// What the registry and the commit protocol need from Orthanc beyond reading series: user
// metadata on series (the registry of a CBCT, the mark on each output), deleting our own
// output series, and finding series by their DICOM UID or all of them (start-up scans).
// OrthancStore implements it over the REST API; the unit tests use an in-memory one.
#include <string>
#include <vector>

namespace disc
{
  // User metadata indices of the plugin (Orthanc accepts 1024..65535 without declaring them in
  // "UserMetadata"; names are not needed because the plugin addresses them by number).
  enum MetadataIndex : int
  {
    kCbctRegistrationsMetadata = 5471,  // on a CBCT series: its registrations, a JSON array
    kOutputMarkMetadata = 5472          // on an output series: {"Entry", "Key", "CBCT", "State"}
  };

  class IResultStore
  {
  public:
    virtual ~IResultStore() = default;

    // False when the series or the metadata does not exist.
    virtual bool GetSeriesMetadata(std::string& value, const std::string& seriesId, int index) = 0;
    // False when the series does not exist (any more).
    virtual bool SetSeriesMetadata(const std::string& seriesId, int index, const std::string& value) = 0;
    virtual bool DeleteSeriesMetadata(const std::string& seriesId, int index) = 0;

    // Only ever called for the plugin's own outputs. False when it was not there.
    virtual bool DeleteSeries(const std::string& seriesId) = 0;

    // Orthanc identifiers of the series with this SeriesInstanceUID (none, or one).
    virtual std::vector<std::string> FindSeriesByUid(const std::string& seriesInstanceUid) = 0;
    virtual std::vector<std::string> ListAllSeries() = 0;
  };
}
