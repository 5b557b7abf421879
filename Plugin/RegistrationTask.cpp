#include "RegistrationTask.h"

#include "Exception.h"
#include "FieldOfView.h"
#include "ImageSeriesWriter.h"
#include "JsonValues.h"
#include "RegWriter.h"
#include "RtStructReader.h"
#include "RtStructWriter.h"
#include "SeriesReader.h"
#include "contours/StructurePropagation.h"
#include "itk/CtCbctPipeline.h"

#include <chrono>

#ifndef DISC_PLUGIN_VERSION
#error DISC_PLUGIN_VERSION must be defined by the build
#endif

namespace disc
{
  namespace
  {
    // Series numbers of the outputs: these bases plus the CBCT's series number modulo 1000
    // (DerivedSeriesNumber), so each fraction's outputs differ and sort after the clinical series.
    const int kRegistrationSeriesBase = 91000;
    const int kCorrectedSeriesBase = 92000;
    const int kStructureSetSeriesBase = 93000;

    // Fractions of the task spent before and after the pipeline.
    const double kReadShare = 0.05;
    const double kWriteShare = 0.10;

    CtSeries ReadSeries(const std::vector<std::string>& files, const char* role)
    {
      try
      {
        return ReadCtSeries(files);
      }
      catch (const Exception& e)
      {
        throw Exception(e.GetKind(), std::string("The ") + role + " series cannot be used: " + e.what());
      }
    }

    void CheckCancel(const std::atomic<bool>* cancel)
    {
      if (cancel != nullptr && cancel->load())
      {
        throw Exception(ErrorKind::Cancelled, "Cancelled");
      }
    }

    Json::Value RigidMetrics(const RigidResult& rigid)
    {
      Json::Value v(Json::objectValue);
      v["Initialization"] = rigid.initialization;
      v["MetricValue"] = FiniteOrNull(rigid.metricValue);
      v["IterationsPerLevel"] = IntArray(rigid.iterationsPerLevel);
      v["RotationDegrees"] = FiniteOrNull(rigid.transform.RotationAngleDegrees());
      Json::Value& t = v["TranslationMm"];
      for (double c : rigid.transform.translation)
      {
        t.append(c);
      }
      v["Seconds"] = rigid.seconds;
      return v;
    }

    Json::Value DeformableMetrics(const RegistrationResult& r, const Mask& valid)
    {
      Json::Value v(Json::objectValue);
      v["Backend"] = r.backend;
      v["IterationsPerLevel"] = IntArray(r.iterationsPerLevel);
      v["DeltaHU"] = FiniteOrNull(r.deltaHU);
      v["HU0"] = FiniteOrNull(r.hu0);
      v["MedianA"] = FiniteOrNull(r.medianA);
      v["AMin"] = FiniteOrNull(r.aMin);
      v["AMax"] = FiniteOrNull(r.aMax);
      v["FinalL"] = r.log.empty() ? Json::Value(Json::nullValue) : FiniteOrNull(r.log.back().l);
      size_t usable = 0;
      for (uint8_t m : valid.voxels)
      {
        usable += m != 0;
      }
      v["ValidFraction"] = valid.voxels.empty() ? 0.0 : static_cast<double>(usable) / valid.voxels.size();
      v["Seconds"] = r.seconds;
      return v;
    }

    std::string DeviceName(const std::string& backend)
    {
      return backend.find("cuda") != std::string::npos || backend.find("CUDA") != std::string::npos ? "cuda" : "cpu";
    }
  }

  RegistrationTaskOutput RunRegistrationTask(const RegistrationTaskInput& input, const TaskProgress& progress,
                                             const std::atomic<bool>* cancel, const LogSink& log)
  {
    const auto start = std::chrono::steady_clock::now();
    auto report = [&](double fraction, const std::string& stage)
    {
      if (progress)
      {
        progress(fraction, stage);
      }
    };

    report(0, "reading the series");
    const CtSeries ct = ReadSeries(input.ctFiles, "CT");
    CheckCancel(cancel);
    const CtSeries cbct = ReadSeries(input.cbctFiles, "CBCT");
    std::optional<StructureSet> structures;
    if (input.structureSetFile)
    {
      try
      {
        structures = ReadRtStruct(*input.structureSetFile);
      }
      catch (const Exception& e)
      {
        throw Exception(e.GetKind(), std::string("The RTSTRUCT cannot be used: ") + e.what());
      }
      if (!structures->frameOfReferenceUid.empty() && structures->frameOfReferenceUid != ct.info.frameOfReferenceUid)
      {
        throw Exception(ErrorKind::BadInput, "The RTSTRUCT is not in the CT's frame of reference");
      }
    }
    CheckCancel(cancel);

    CtCbctPipeline pipeline(input.parameters);
    pipeline.SetLogSink(log);
    pipeline.SetCancelFlag(cancel);
    pipeline.SetProgressCallback([&](const PipelineProgress& p)
    {
      std::string stage = p.stage;
      if (p.stage == "deformable")
      {
        stage += " level " + std::to_string(p.level) + " iteration " + std::to_string(p.iteration);
      }
      report(kReadShare + (1 - kReadShare - kWriteShare) * p.fraction, stage);
    });
    const CtCbctResult result = pipeline.Run(ct.image, cbct.image);
    CheckCancel(cancel);
    report(1 - kWriteShare, "writing the results");

    RegistrationTaskOutput output;

    DerivedSeriesOptions corrected;
    corrected.seriesNumber = DerivedSeriesNumber(kCorrectedSeriesBase, cbct.info.seriesNumber);
    corrected.seriesDescription = DerivedSeriesDescription(input.descriptions.correctedCbct, cbct.info);
    corrected.derivationDescription = std::string("DISC intensity correction (") + ToString(input.parameters.mode) +
                                      ") of the CBCT against the deformed planning CT";
    corrected.softwareVersions = DISC_PLUGIN_VERSION;
    WrittenSeries correctedSeries =
      WriteDerivedImageSeries(result.registration.correctedFixed, cbct.info, input.cbctFiles, corrected);
    output.correctedSeriesUid = correctedSeries.info.seriesInstanceUid;
    output.correctedCbct = std::move(correctedSeries.instances);

    DeformableRegistrationInput reg;
    reg.fixed = cbct.info;
    reg.moving = ct.info;
    reg.cbctToCt = result.rigid.transform;
    reg.field = &result.registration.field;
    reg.gridSpacingMm = input.regGridSpacingMm;
    reg.seriesNumber = DerivedSeriesNumber(kRegistrationSeriesBase, cbct.info.seriesNumber);
    reg.seriesDescription = DerivedSeriesDescription(input.descriptions.registration, cbct.info);
    reg.softwareVersions = DISC_PLUGIN_VERSION;
    output.registration = WriteDeformableRegistration(reg);

    Json::Value structureMetrics(Json::arrayValue);
    if (structures)
    {
      // Contours are kept where the CBCT has an image (not on its padding, not beyond its slab).
      const Mask fieldOfView = EstimateCbctFieldOfView(cbct.image, input.parameters.cbctPaddingValue);
      PropagationOptions propagation;
      propagation.imageRegion = &fieldOfView;
      std::vector<Structure> propagated;
      RtStructOptions options;
      for (const Structure& s : structures->structures)
      {
        CheckCancel(cancel);
        PropagationReport kept;
        propagated.push_back(PropagateStructure(s, ct.image.geometry, result.registration.field, result.rigid.transform,
                                                propagation, &kept));
        options.observations.push_back(PropagationObservation(s.name, kept.ShareKept()));
        Json::Value m(Json::objectValue);
        m["Name"] = s.name;
        m["ContoursOnCT"] = static_cast<Json::UInt64>(s.contours.size());
        m["ContoursOnCBCT"] = static_cast<Json::UInt64>(propagated.back().contours.size());
        m["ShareOfVolumeInFieldOfView"] = kept.ShareKept();
        m["Observation"] = options.observations.back().label;
        structureMetrics.append(m);
        if (options.observations.back().label != "PROPAGATED" && log)
        {
          log(LogLevel::Warning, "structure " + s.name + " cut at the CBCT's field of view: " +
                                   options.observations.back().label);
        }
      }
      options.seriesNumber = DerivedSeriesNumber(kStructureSetSeriesBase, cbct.info.seriesNumber);
      options.seriesDescription = DerivedSeriesDescription(input.descriptions.structureSet, cbct.info);
      options.description = PropagatedSetDescription(structures->label, cbct.info);
      options.predecessorSopInstanceUid = structures->sopInstanceUid;
      output.structureSet = WriteRtStruct(propagated, cbct.info, cbct.image.geometry, options);
    }

    output.metrics["Rigid"] = RigidMetrics(result.rigid);
    output.metrics["Deformable"] = DeformableMetrics(result.registration, result.valid);
    output.metrics["Structures"] = structureMetrics;
    output.metrics["CBCTSlices"] = static_cast<Json::UInt64>(cbct.info.sopInstanceUids.size());
    output.metrics["CTSlices"] = static_cast<Json::UInt64>(ct.info.sopInstanceUids.size());
    output.device = DeviceName(result.registration.backend);
    output.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report(1, "done");
    return output;
  }
}
