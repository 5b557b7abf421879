#include "Configuration.h"

#include "Exception.h"

#include <set>

namespace disc
{
  namespace
  {
    // Defaults: Varian OBI ("CBCT ...", "Varian Medical Systems", stations "OBI..." / TrueBeam
    // names) and Elekta XVI ("XVI ...", "ELEKTA", stations "XVI...") exports, and MIM's renamed
    // Varian series ("Aligned CB07").
    const char* const kDefaultCbctDescription = "\\bCBCT|cone[ -_]?beam|\\bCB[0-9]+\\b|\\bXVI\\b|\\bOBI\\b";
    const char* const kDefaultCbctManufacturer = "varian|elekta";
    const char* const kDefaultCbctStation = "\\bOBI|\\bXVI|truebeam|halcyon|ethos|clinac|versa|synergy|infinity";
    const char* const kDefaultCbctImageType = "\\bCBCT\\b|cone[ -_]?beam";

    // Reads one JSON object, remembering which keys were used so that leftovers (typos) can be
    // reported by name.
    class ObjectReader
    {
    public:
      ObjectReader(const Json::Value& value, std::string where) :
        value_(value),
        where_(std::move(where))
      {
        if (!value_.isObject())
        {
          throw Exception(ErrorKind::BadParameter, where_ + " must be a JSON object");
        }
      }

      std::string Key(const std::string& name) const
      {
        return where_ + "." + name;
      }

      const Json::Value* Find(const std::string& name)
      {
        used_.insert(name);
        return value_.isMember(name) ? &value_[name] : nullptr;
      }

      void Bool(bool& target, const std::string& name)
      {
        if (const Json::Value* v = Find(name))
        {
          if (!v->isBool())
          {
            throw Exception(ErrorKind::BadParameter, Key(name) + " must be true or false");
          }
          target = v->asBool();
        }
      }

      void Int(int& target, const std::string& name, int minimum, int maximum)
      {
        if (const Json::Value* v = Find(name))
        {
          if (!v->isInt() || v->asInt() < minimum || v->asInt() > maximum)
          {
            throw Exception(ErrorKind::BadParameter, Key(name) + " must be an integer in [" + std::to_string(minimum) +
                            ", " + std::to_string(maximum) + "]");
          }
          target = v->asInt();
        }
      }

      void Double(double& target, const std::string& name)
      {
        if (const Json::Value* v = Find(name))
        {
          if (!v->isNumeric())
          {
            throw Exception(ErrorKind::BadParameter, Key(name) + " must be a number");
          }
          target = v->asDouble();
        }
      }

      void String(std::string& target, const std::string& name)
      {
        if (const Json::Value* v = Find(name))
        {
          if (!v->isString())
          {
            throw Exception(ErrorKind::BadParameter, Key(name) + " must be a string");
          }
          target = v->asString();
        }
      }

      void RejectUnknownKeys() const
      {
        for (const std::string& name : value_.getMemberNames())
        {
          if (used_.count(name) == 0)
          {
            throw Exception(ErrorKind::BadParameter, Key(name) + ": unknown key");
          }
        }
      }

    private:
      const Json::Value& value_;
      std::string where_;
      std::set<std::string> used_;
    };

    void ReadPattern(Pattern& target, ObjectReader& reader, const std::string& name)
    {
      std::string source = target.source;
      reader.String(source, name);
      target = MakePattern(source, reader.Key(name));
    }

  }

  bool Pattern::Matches(const std::string& text) const
  {
    return !source.empty() && std::regex_search(text, regex);
  }

  Pattern MakePattern(const std::string& source, const std::string& where)
  {
    Pattern pattern;
    pattern.source = source;
    if (!source.empty())
    {
      try
      {
        pattern.regex = std::regex(source, std::regex::ECMAScript | std::regex::icase);
      }
      catch (const std::regex_error& e)
      {
        throw Exception(ErrorKind::BadParameter, where + " is not a valid regular expression (" + e.what() + "): " + source);
      }
    }
    return pattern;
  }

  std::string DefaultNodeId(const std::string& hostName, int httpPort)
  {
    return (hostName.empty() ? std::string("orthanc") : hostName.substr(0, 50)) + ":" + std::to_string(httpPort);
  }

  Configuration DefaultConfiguration()
  {
    Configuration config;
    config.cbct.seriesDescription = MakePattern(kDefaultCbctDescription, "default");
    config.cbct.manufacturer = MakePattern(kDefaultCbctManufacturer, "default");
    config.cbct.stationName = MakePattern(kDefaultCbctStation, "default");
    config.cbct.imageType = MakePattern(kDefaultCbctImageType, "default");
    return config;
  }

  Configuration ParseConfiguration(const Json::Value& section)
  {
    Configuration config = DefaultConfiguration();
    ObjectReader reader(section, "DISC");

    reader.Bool(config.enabled, "Enable");
    reader.Bool(config.automaticProcessing, "AutomaticProcessing");
    reader.Int(config.concurrentJobs, "ConcurrentJobs", 1, 64);
    reader.Int(config.jobPriority, "JobPriority", -1000, 1000);
    reader.Int(config.synchronousTimeoutSeconds, "SynchronousTimeout", 1, 3600);

    std::string device = ToString(config.parameters.device);
    reader.String(device, "Device");
    try
    {
      config.parameters.device = ParseDeviceChoice(device);
    }
    catch (const Exception& e)
    {
      throw Exception(ErrorKind::BadParameter, reader.Key("Device") + ": " + e.what());
    }

    if (const Json::Value* rules = reader.Find("CbctRules"))
    {
      ObjectReader r(*rules, reader.Key("CbctRules"));
      ReadPattern(config.cbct.seriesDescription, r, "SeriesDescription");
      ReadPattern(config.cbct.manufacturer, r, "Manufacturer");
      ReadPattern(config.cbct.stationName, r, "StationName");
      ReadPattern(config.cbct.imageType, r, "ImageType");
      r.RejectUnknownKeys();
    }

    if (const Json::Value* rules = reader.Find("PlanningCtRules"))
    {
      ObjectReader r(*rules, reader.Key("PlanningCtRules"));
      ReadPattern(config.planningCt.seriesDescription, r, "SeriesDescription");
      r.Bool(config.planningCt.preferStructureSetReference, "PreferStructureSetReference");
      r.RejectUnknownKeys();
    }

    if (const Json::Value* outputs = reader.Find("OutputSeriesDescriptions"))
    {
      ObjectReader r(*outputs, reader.Key("OutputSeriesDescriptions"));
      r.String(config.outputs.registration, "Registration");
      r.String(config.outputs.correctedCbct, "CorrectedCBCT");
      r.String(config.outputs.structureSet, "RTSTRUCT");
      r.RejectUnknownKeys();
      for (const std::string* text : {&config.outputs.registration, &config.outputs.correctedCbct,
                                      &config.outputs.structureSet})
      {
        if (text->empty() || text->size() > 64)
        {
          throw Exception(ErrorKind::BadParameter, reader.Key("OutputSeriesDescriptions") +
                          ": descriptions must have 1 to 64 characters (DICOM LO)");
        }
      }
    }

    reader.Double(config.regGridSpacingMm, "RegGridSpacing");
    if (config.regGridSpacingMm < 0 || config.regGridSpacingMm > 50)
    {
      throw Exception(ErrorKind::BadParameter,
                      reader.Key("RegGridSpacing") + " must be 0 (the CBCT grid) or a spacing in mm up to 50");
    }
    reader.String(config.forwardTo, "ForwardTo");

    reader.String(config.nodeId, "NodeId");
    if (config.nodeId.size() > 64 ||
        !std::regex_match(config.nodeId, std::regex("[A-Za-z0-9._:-]*")))
    {
      throw Exception(ErrorKind::BadParameter, reader.Key("NodeId") +
                      " must have at most 64 letters, digits or . _ : - (empty: host name and HTTP port)");
    }
    reader.Int(config.leaseSeconds, "LeaseSeconds", 3, 3600);

    if (const Json::Value* parameters = reader.Find("Parameters"))
    {
      ApplyParametersJson(config.parameters, *parameters, reader.Key("Parameters"), false);
    }
    else
    {
      config.parameters.Validate();
    }

    reader.RejectUnknownKeys();
    return config;
  }
}
