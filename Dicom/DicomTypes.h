#pragma once
// Plain descriptions of DICOM patients, studies, series and encoded instances shared by the
// readers and writers of disc_dicom (no DCMTK types in the public headers).
#include <string>
#include <vector>

namespace disc
{
  // The Manufacturer of the plugin's outputs (their Contributing Equipment for derived images).
  constexpr const char* kDiscManufacturer = "DISC-Orthanc";

  // Patient and General Study module values, copied into every object written for that study.
  struct PatientStudy
  {
    std::string characterSet;  // Specific Character Set of the source (empty: ASCII)
    std::string patientName;
    std::string patientId;
    std::string patientBirthDate;
    std::string patientSex;
    std::string studyInstanceUid;  // empty in a writer's input: a new study
    std::string studyDate;
    std::string studyTime;
    std::string studyId;
    std::string studyDescription;
    std::string accessionNumber;
    std::string referringPhysicianName;
  };

  struct InstanceReference
  {
    std::string sopClassUid;
    std::string sopInstanceUid;
  };

  // An image series as read, or as written.
  struct SeriesInfo
  {
    PatientStudy study;
    std::string seriesInstanceUid;
    std::string frameOfReferenceUid;
    std::string modality;
    std::string seriesDescription;
    std::string manufacturer;
    std::string stationName;
    std::string imageType;  // values joined by '\', e.g. "ORIGINAL\PRIMARY\AXIAL"
    int seriesNumber = 0;
    std::string derivationDescription;              // of the first instance
    std::vector<std::string> contributingManufacturers;  // its Contributing Equipment Sequence
    std::string sopClassUid;                   // of every instance
    std::vector<std::string> sopInstanceUids;  // in slice order: entry k is slice k of the volume

    std::vector<InstanceReference> InstanceReferences() const
    {
      std::vector<InstanceReference> references;
      for (const auto& uid : sopInstanceUids)
      {
        references.push_back({sopClassUid, uid});
      }
      return references;
    }
  };

  // One DICOM Part-10 file, encoded in memory (what Orthanc's /instances takes).
  struct DicomInstance
  {
    std::string sopInstanceUid;
    std::string bytes;
  };
}
