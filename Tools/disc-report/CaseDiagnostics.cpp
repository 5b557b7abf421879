#include "CaseDiagnostics.h"

#include "TissueRegions.h"

namespace disc
{
  namespace
  {
    std::vector<TissueRegion> RegionsOf(const SyntheticCase& c)
    {
      return TissueRegions(c.cbctPrimary, StructureMask(c.cbctLabels, Label_Body), c.cbctFov);
    }
  }

  CaseDiagnostics DiagnoseDisc(const SyntheticCase& c, const CaseResult& disc, const RegistrationParams& params)
  {
    CaseDiagnostics d;
    const RegistrationResult& r = disc.registration;
    d.deltaHU = r.deltaHU;
    d.hu0 = r.hu0;
    d.medianA = r.medianA;
    d.aMin = r.aMin;
    d.aMax = r.aMax;
    // The engine's static image: the CBCT after the global mean match.
    Image fixed = c.cbct;
    for (float& v : fixed.voxels)
    {
      v += static_cast<float>(r.deltaHU);
    }
    d.maskReasons = DiscMaskReasons(fixed, r.deformedMoving, disc.valid, params.patchRadius, r.hu0, r.aMin, r.aMax);
    d.mask.push_back({"valid", CountMaskReasons(d.maskReasons, disc.valid)});
    for (const TissueRegion& region : RegionsOf(c))
    {
      d.mask.push_back({region.name, CountMaskReasons(d.maskReasons, region.mask)});
    }
    for (int level = static_cast<int>(r.iterationsPerLevel.size()) - 1; level >= 0; level--)
    {
      LevelTrace t;
      t.level = level;
      for (const IterationRecord& record : r.log)
      {
        if (record.level != level)
        {
          continue;
        }
        if (t.iterations == 0)
        {
          t.firstMaskedFraction = record.maskedFraction;
        }
        t.iterations++;
        t.lastMaskedFraction = record.maskedFraction;
        t.lastL = record.l;
      }
      d.levels.push_back(t);
    }
    return d;
  }

  void AddTissueErrors(CaseDiagnostics& d, const SyntheticCase& c,
                       const std::vector<std::pair<std::string, const DisplacementField*>>& fields)
  {
    std::vector<TissueRegion> regions = RegionsOf(c);
    if (!d.maskReasons.voxels.empty())
    {
      const Mask body = StructureMask(c.cbctLabels, Label_Body);
      TissueRegion masked{"DISC mask: rejected", Mask(body.geometry, 0)};
      TissueRegion kept{"DISC mask: kept", Mask(body.geometry, 0)};
      for (size_t v = 0; v < body.voxels.size(); v++)
      {
        const uint8_t why = d.maskReasons.voxels[v];
        if (body.voxels[v] && !(why & MaskReason_NotValid))
        {
          (why ? masked : kept).mask.voxels[v] = 1;
        }
      }
      regions.push_back(std::move(masked));
      regions.push_back(std::move(kept));
    }
    for (const TissueRegion& region : regions)
    {
      RegionErrors e;
      e.region = region.name;
      for (uint8_t v : region.mask.voxels)
      {
        e.voxels += v != 0;
      }
      for (const auto& [name, field] : fields)
      {
        e.methods.push_back(name);
        e.errors.push_back(FieldError(*field, c.truth, region.mask));
      }
      d.tissues.push_back(std::move(e));
    }
  }
}
