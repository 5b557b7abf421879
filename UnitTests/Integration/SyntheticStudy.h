#pragma once
// A tiny analytic CT/CBCT study for the plugin's tests, written as DICOM with disc_dicom: a
// planning CT with two structures (RTSTRUCT), and a Varian-like CBCT of the same anatomy moved
// by a known shift with a CBCT-like gain and offset, sharing the CT's frame of reference (as
// real "aligned" CBCTs do), carrying the acquisition attributes a scanner writes (patient
// position, KVP, acquisition date and time, body part, a private block). The truth of a
// structure on any grid is known analytically.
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
    // Markup characters, so that every page showing it proves it escapes DICOM values.
    std::string patientName = "Synthetic^<script>x</script> & \"Q\"";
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

  // A second fraction's CBCT of the study, CBCT-sized in-plane: 512 x 512 x 14 voxels of
  // 0.25 x 0.25 x 3 mm, the same moved anatomy, reconstructed only within a cylinder of
  // kWideFieldOfViewRadiusMm about kWideFieldOfViewCentre (LPS x, y), -1000 outside. Its field of
  // view cuts the "Block" structure and holds the "Sphere"; the planning CT extends beyond it.
  const double kWideFieldOfViewRadiusMm = 40;
  const Vec3 kWideFieldOfViewCentre{{18, 0, 0}};
  WrittenSeries MakeWideCbct(const SyntheticStudy& study);

  // Names of the structures, and the truth of one of them on `grid` once the anatomy has moved
  // by `shiftMm` (zero: the CT's anatomy). Throws std::invalid_argument for an unknown name.
  std::vector<std::string> SyntheticStructureNames();
  Mask SyntheticStructureMask(const std::string& name, const Geometry& grid, const Vec3& shiftMm);

  double Dice(const Mask& a, const Mask& b);
}
