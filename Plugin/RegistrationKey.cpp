#include "RegistrationKey.h"

#include "ParamsJson.h"

#include <json/writer.h>

#include <cstdint>
#include <cstdio>

namespace disc
{
  namespace
  {
    // FNV-1a, 64 bits, twice with different offsets: a 128-bit digest without a crypto library
    // (collisions are not an attack surface here: the inputs are the server's own identifiers).
    uint64_t Fnv1a(const std::string& text, uint64_t hash)
    {
      for (unsigned char c : text)
      {
        hash ^= c;
        hash *= 1099511628211ull;
      }
      return hash;
    }

    std::string Hex(uint64_t value)
    {
      char text[17];
      std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(value));
      return text;
    }
  }

  RegistrationKey MakeRegistrationKey(const std::string& ctSeriesId, const std::string& cbctSeriesId,
                                      const std::string& structureSetId, const Json::Value& parameters,
                                      size_t cbctInstances)
  {
    Json::Value relevant = parameters;
    if (relevant.isObject())
    {
      relevant.removeMember("Device");
    }
    Json::StreamWriterBuilder builder;
    builder["indentation"] = "";  // jsoncpp writes members sorted: one text per value
    const std::string canonical = ctSeriesId + '\n' + cbctSeriesId + '\n' + structureSetId + '\n' +
                                  Json::writeString(builder, relevant);
    RegistrationKey key;
    key.base = Hex(Fnv1a(canonical, 14695981039346656037ull)) + Hex(Fnv1a(canonical, 0x9e3779b97f4a7c15ull));
    key.text = key.base + "-" + std::to_string(cbctInstances);
    return key;
  }

  RegistrationKey KeyOfRequest(const RegistrationRequest& request)
  {
    return MakeRegistrationKey(request.ct.id, request.cbct.id,
                               request.structureSet ? request.structureSet->instanceId : std::string(),
                               ParametersToJson(request.parameters), request.cbct.instances.size());
  }
}
