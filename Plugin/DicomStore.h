#pragma once
// What the plugin needs to know about the resources held by Orthanc, as plain data, and the
// interface that fetches it. The Orthanc implementation (OrthancStore) goes through the REST
// API; tests use an in-memory one, so that request validation and the choice of a planning CT
// are tested without a server.
#include <string>
#include <vector>

namespace disc
{
  struct StoredSeries
  {
    std::string id;          // Orthanc identifiers
    std::string studyId;
    std::string patientId;
    std::string patientName;  // DICOM PatientName / PatientID, for messages and listings
    std::string dicomPatientId;
    std::string seriesInstanceUid;
    std::string frameOfReferenceUid;
    std::string modality;
    std::string seriesDescription;
    std::string manufacturer;
    std::string stationName;
    std::string imageType;     // backslash-joined values of the first instance
    std::string dateTime;      // SeriesDate + SeriesTime (else the study's), sortable text
    std::vector<std::string> instances;
    // What marks a series written by DISC whatever its description and Image Type became: the
    // Manufacturers of the first instance's Contributing Equipment Sequence, and the output
    // mark the plugin keeps in the series' metadata (ResultStore.h), when it has one.
    std::vector<std::string> contributingManufacturers;
    bool hasOutputMark = false;
  };

  struct StoredStructureSet
  {
    std::string instanceId;
    std::string seriesId;
    std::string patientId;
    std::string dateTime;  // StructureSetDate + StructureSetTime, else the series'
    std::vector<std::string> referencedSeriesUids;  // from the Referenced Frame of Reference Sequence
  };

  class IDicomStore
  {
  public:
    virtual ~IDicomStore() = default;

    // False when no series has this Orthanc identifier.
    virtual bool LookupSeries(StoredSeries& info, const std::string& seriesId) = 0;

    // False when no instance has this identifier or it is not an RTSTRUCT.
    virtual bool LookupStructureSet(StoredStructureSet& info, const std::string& instanceId) = 0;

    // Every series / RTSTRUCT instance of the patient (Orthanc patient identifier).
    virtual std::vector<StoredSeries> ListPatientSeries(const std::string& patientId) = 0;
    virtual std::vector<StoredStructureSet> ListPatientStructureSets(const std::string& patientId) = 0;
  };
}
