// disc-integration-case: the data side of the plugin's integration test.
//   make DIR              writes the synthetic study as DICOM files:
//                           DIR/ct, DIR/cbct, DIR/rtstruct (the study of SyntheticStudy.h),
//                           DIR/other-patient (a CT of another patient),
//                           DIR/cbct-broken (a CBCT series with a missing slice),
//                           DIR/cbct-gap (the same, described as a CBCT),
//                           DIR/cbct-wide (a 512-wide CBCT of a second fraction whose field of
//                           view cuts a structure) and DIR/cbct-wide.json (that field of view)
//   patients DIR COUNT    the study (CT, CBCT, RTSTRUCT) of COUNT more patients, DIR/patient-K/
//                         {ct,cbct,rtstruct} for K = 1..COUNT (PatientID DISC-SOAK-K), for the soak
//   dice DIR RTSTRUCT     Dice of each propagated structure (RTSTRUCT file on the CBCT) against
//                         the known truth on the CBCT grid, one JSON object on stdout
#include "DicomFiles.h"
#include "Exception.h"
#include "ImageSeriesWriter.h"
#include "RtStructReader.h"
#include "SeriesReader.h"
#include "SyntheticStudy.h"
#include "contours/ContourRasterizer.h"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

namespace
{
  int Make(const std::string& dir)
  {
    const disc::SyntheticStudy study = disc::MakeSyntheticStudy();
    disc::WriteInstances(study.ct.instances, dir + "/ct", "ct");
    disc::WriteInstances(study.cbct.instances, dir + "/cbct", "cbct");
    disc::WriteInstances({study.structureSet}, dir + "/rtstruct", "rtstruct");

    disc::SyntheticStudyOptions other;
    other.patientId = "DISC-TEST-2";
    other.patientName = "Other^Patient";
    disc::WriteInstances(disc::MakeSyntheticStudy(other).ct.instances, dir + "/other-patient", "ct");

    // Not a volume: slice 4 missing. Described so that the CBCT rules ignore it on arrival.
    disc::CtSeries cbct = disc::ReadCtSeries([&] {
      std::vector<std::string> files;
      for (const auto& i : study.cbct.instances)
      {
        files.push_back(i.bytes);
      }
      return files;
    }());
    disc::ImageSeriesOptions broken;
    broken.study = cbct.info.study;
    broken.frameOfReferenceUid = cbct.info.frameOfReferenceUid;
    broken.seriesNumber = 3;
    broken.seriesDescription = "Incomplete scan";
    broken.manufacturer = "Acme";
    disc::WrittenSeries written = disc::WriteImageSeries(cbct.image, broken);
    written.instances.erase(written.instances.begin() + 4);
    disc::WriteInstances(written.instances, dir + "/cbct-broken", "broken");

    // The same gap in a series the CBCT rules take for a CBCT: its automatic job fails.
    broken.seriesNumber = 9;
    broken.seriesDescription = "CBCT fx9";
    broken.manufacturer = "Varian Medical Systems";
    disc::WrittenSeries gap = disc::WriteImageSeries(cbct.image, broken);
    gap.instances.erase(gap.instances.begin() + 4);
    disc::WriteInstances(gap.instances, dir + "/cbct-gap", "gap");

    disc::WriteInstances(disc::MakeWideCbct(study).instances, dir + "/cbct-wide", "wide");
    std::ofstream(dir + "/cbct-wide.json") << "{\"FieldOfViewRadiusMm\": " << disc::kWideFieldOfViewRadiusMm
                                           << ", \"FieldOfViewCentre\": [" << disc::kWideFieldOfViewCentre[0] << ", "
                                           << disc::kWideFieldOfViewCentre[1] << "], \"ShiftMm\": ["
                                           << study.options.shiftMm[0] << ", " << study.options.shiftMm[1] << ", "
                                           << study.options.shiftMm[2] << "]}\n";
    std::cout << dir << std::endl;
    return 0;
  }

  int MakePatients(const std::string& dir, int count)
  {
    for (int k = 1; k <= count; k++)
    {
      disc::SyntheticStudyOptions options;
      options.patientId = "DISC-SOAK-" + std::to_string(k);
      options.patientName = "Soak^Patient " + std::to_string(k);
      const disc::SyntheticStudy study = disc::MakeSyntheticStudy(options);  // new UIDs each time
      const std::string patient = dir + "/patient-" + std::to_string(k);
      disc::WriteInstances(study.ct.instances, patient + "/ct", "ct");
      disc::WriteInstances(study.cbct.instances, patient + "/cbct", "cbct");
      disc::WriteInstances({study.structureSet}, patient + "/rtstruct", "rtstruct");
    }
    return 0;
  }

  int DiceOf(const std::string& dir, const std::string& rtstructPath)
  {
    const disc::SyntheticStudy study = disc::MakeSyntheticStudy();
    const disc::CtSeries cbct = disc::ReadCtSeriesDirectory(dir + "/cbct");
    const disc::StructureSet rt = disc::ReadRtStruct(disc::ReadFileBytes(rtstructPath));
    std::cout << "{";
    const char* separator = "";
    for (const disc::Structure& s : rt.structures)
    {
      const disc::Mask found = disc::RasterizeContours(s.contours, cbct.image.geometry);
      const disc::Mask truth = disc::SyntheticStructureMask(s.name, cbct.image.geometry, study.options.shiftMm);
      const disc::Mask unmoved = disc::SyntheticStructureMask(s.name, cbct.image.geometry, {{0, 0, 0}});
      std::printf("%s\"%s\": {\"Dice\": %.4f, \"DiceWithoutRegistration\": %.4f}", separator, s.name.c_str(),
                  disc::Dice(found, truth), disc::Dice(unmoved, truth));
      std::fflush(stdout);
      separator = ", ";
    }
    std::cout << "}" << std::endl;
    return 0;
  }
}

int main(int argc, char** argv)
{
  try
  {
    const std::string command = argc > 1 ? argv[1] : "";
    if (command == "make" && argc == 3)
    {
      return Make(argv[2]);
    }
    if (command == "patients" && argc == 4)
    {
      return MakePatients(argv[2], std::stoi(argv[3]));
    }
    if (command == "dice" && argc == 4)
    {
      return DiceOf(argv[2], argv[3]);
    }
    std::cerr << "usage: disc-integration-case make DIR | patients DIR COUNT | dice DIR RTSTRUCT_FILE" << std::endl;
    return 2;
  }
  catch (const std::exception& e)
  {
    std::cerr << "disc-integration-case: " << e.what() << std::endl;
    return 1;
  }
}
