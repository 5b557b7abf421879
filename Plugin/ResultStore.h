#pragma once
// What the registry and the commit protocol need from Orthanc beyond reading series: user
// metadata on series (the registry of a CBCT, the mark on each output), deleting our own
// output series, and finding series by their DICOM UID or all of them (start-up scans).
// OrthancStore implements it over the REST API; the unit tests use an in-memory one.
//
// Several Orthanc servers may share the index (PostgreSQL), so every change of the plugin's
// metadata is a compare-and-swap on Orthanc's revision of it (ETag / If-Match): a write names
// the revision it read, and loses (Conflict) when another writer changed the value meanwhile.
// Orthanc creates an absent metadata whatever If-Match says, unless another writer created it
// first: the create of two racing writers has one winner as well (checked against PostgreSQL
// by UnitTests/Integration/multinode_checks.py).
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

  enum class WriteResult
  {
    Written,
    Conflict,  // the revision is not the one named: re-read and try again
    Gone       // the series does not exist (any more)
  };

  class IResultStore
  {
  public:
    virtual ~IResultStore() = default;

    // The value and its revision token; false when the series or the metadata does not exist.
    virtual bool ReadSeriesMetadata(std::string& value, std::string& revision, const std::string& seriesId,
                                    int index) = 0;
    // Writes when the metadata is still at `revision`; an empty `revision`: only if absent.
    virtual WriteResult WriteSeriesMetadata(const std::string& seriesId, int index, const std::string& value,
                                            const std::string& revision) = 0;
    virtual WriteResult DeleteSeriesMetadataAt(const std::string& seriesId, int index, const std::string& revision) = 0;

    // False when the series or the metadata does not exist.
    bool GetSeriesMetadata(std::string& value, const std::string& seriesId, int index);
    // Last writer wins (the marks of outputs, which only their job writes). False when the
    // series does not exist (any more).
    bool SetSeriesMetadata(const std::string& seriesId, int index, const std::string& value);
    bool DeleteSeriesMetadata(const std::string& seriesId, int index);

    // Only ever called for the plugin's own outputs. False when it was not there.
    virtual bool DeleteSeries(const std::string& seriesId) = 0;

    // Orthanc identifiers of the series with this SeriesInstanceUID (none, or one).
    virtual std::vector<std::string> FindSeriesByUid(const std::string& seriesInstanceUid) = 0;
    virtual std::vector<std::string> ListAllSeries() = 0;
  };
}
