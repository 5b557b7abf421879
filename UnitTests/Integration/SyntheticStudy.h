#pragma once
// A tiny analytic CT/CBCT study for the plugin's tests, written as DICOM with disc_dicom: a
// planning CT with two structures (RTSTRUCT), and a Varian-like CBCT of the same anatomy moved
// by a known shift with a CBCT-like gain and offset, sharing the CT's frame of reference (as
// real "aligned" CBCTs do). The truth of a structure on any grid is known analytically.
#include "DicomTypes.h"
#include "ImageSeriesWriter.h"
#include "Volume.h"
#include "Structure.h"

#include <string>
#include <vector>

namespace disc
{
  struct SyntheticStudyOptions
  {
    std::string patientId = "DISC-TEST-1";
    std::string patientName = "Synthetic^Study";
    Vec3 shiftMm{{4, -2, 3}};  // CBCT anatomy = CT anatomy translated by this (LPS mm)
    float gain = 0.9f;         // CBCT = gain * CT + offset inside the body
    float offset = -40;
  };

  struct SyntheticStudy
  {
    SyntheticStudyOptions options;
    Geometry ctGrid;
    Geometry cbctGrid;
    WrittenSeries ct;
    WrittenSeries cbct;
    DicomInstance structureSet;  // RTSTRUCT on the CT: "Sphere" and "Block"
    std::vector<Structure> structures;
  };

  SyntheticStudy MakeSyntheticStudy(const SyntheticStudyOptions& options = SyntheticStudyOptions());

  // Names of the structures, and the truth of one of them on `grid` once the anatomy has moved
  // by `shiftMm` (zero: the CT's anatomy). Throws std::invalid_argument for an unknown name.
  std::vector<std::string> SyntheticStructureNames();
  Mask SyntheticStructureMask(const std::string& name, const Geometry& grid, const Vec3& shiftMm);

  double Dice(const Mask& a, const Mask& b);
}
