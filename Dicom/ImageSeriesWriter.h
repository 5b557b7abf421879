#pragma once
// Volume -> CT Image Storage series, one instance per slice k, with DCMTK: a new series from
// scratch (synthetic CT/CBCT), or a series derived slice by slice from a source series (the
// corrected CBCT), which keeps every attribute of its source that still describes the image.
#include "DicomTypes.h"
#include "Volume.h"

#include <string>
#include <vector>

namespace disc
{
  struct ImageSeriesOptions
  {
    PatientStudy study;               // empty studyInstanceUid: a new study
    std::string frameOfReferenceUid;  // empty: a new frame of reference
    std::string seriesInstanceUid;    // empty: a new series
    int seriesNumber = 1;
    std::string seriesDescription;
    std::string manufacturer = "DISC-Orthanc";
    std::string stationName;
    std::string institutionName;
    // DERIVED\SECONDARY\AXIAL instead of ORIGINAL\PRIMARY\AXIAL.
    bool derived = false;
    std::string derivationDescription;  // written when not empty
    // Source Image Sequence: empty, or one reference per slice (slice k derives from entry k).
    std::vector<InstanceReference> sourceImages;
    double windowCenter = 40;
    double windowWidth = 400;
  };

  struct WrittenSeries
  {
    SeriesInfo info;  // what was written, with the UIDs chosen (study, series, frame, instances)
    std::vector<DicomInstance> instances;  // slice order
  };

  // Values are stored as signed 16-bit integers with one Rescale Slope/Intercept for the whole
  // series: slope 1 and intercept 0 when the value range fits, otherwise chosen so that it does
  // (values are rounded to the stored precision). Slices are written along the image's k axis;
  // Image Position (Patient) of slice k is geometry.IndexToPoint(0, 0, k). Throws
  // disc::Exception(BadInput) for an invalid geometry or non-finite voxels, BadParameter for
  // sourceImages of the wrong length.
  WrittenSeries WriteImageSeries(const Image& image, const ImageSeriesOptions& options);

  struct DerivedSeriesOptions
  {
    std::string seriesInstanceUid;  // empty: a new series
    int seriesNumber = 1;
    std::string seriesDescription;
    std::string derivationDescription;
    double windowCenter = 40;
    double windowWidth = 400;
    // Added to the Contributing Equipment Sequence as "Processing Equipment" (the source's
    // Manufacturer, Station Name... describe the scanner that acquired the image and stay).
    std::string manufacturer = "DISC-Orthanc";
    std::string softwareVersions;
  };

  // New pixel values for the slices of `source` (its instances, in any order, in `sourceFiles`;
  // `image` on the grid they form, slice k = source.sopInstanceUids[k]). Each instance is the
  // source instance of its slice with only what the new pixels invalidate changed: SOP Instance,
  // Series Instance UID, Series Number/Date/Time/Description, Image Type DERIVED\SECONDARY (its
  // other values kept), Content and Instance Creation Date/Time, Derivation Description, Source
  // Image Sequence (the source slice), Contributing Equipment (ours appended), the Image Pixel module (16-bit signed, one rescale for the
  // series as in WriteImageSeries) and the window; attributes computed from the old pixels (pixel
  // value ranges, padding, LUTs, icon) and private elements are removed. Patient, study, frame of
  // reference, equipment, acquisition (KVP, dates and times, patient position, body part...) and
  // geometry stay as the source has them. Throws disc::Exception(BadInput) when a slice of
  // `source` has no file or the image does not have one slice per source instance.
  WrittenSeries WriteDerivedImageSeries(const Image& image, const SeriesInfo& source,
                                        const std::vector<std::string>& sourceFiles,
                                        const DerivedSeriesOptions& options);

  // Series number of an output derived from a series numbered `sourceSeriesNumber`: `base`
  // (a multiple of 1000, e.g. 92000) plus the source's number modulo 1000, so that the outputs
  // of each CBCT fraction get their own numbers and still sort after the clinical series.
  int DerivedSeriesNumber(int base, int sourceSeriesNumber);

  // "<prefix> of <source description> (series <number>)", shortened to DICOM LO's 64 characters
  // by cutting the source's description.
  std::string DerivedSeriesDescription(const std::string& prefix, const SeriesInfo& source);
}
