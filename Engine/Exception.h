#pragma once
// The one exception type of the product: every failure (bad input, bad parameter, a bad
// request, CUDA, Orthanc, cancellation) is reported through it, with a message a user can act
// on and a kind that decides how it is answered (the plugin's HTTP status, the CLI's exit code).
#include <stdexcept>
#include <string>

namespace disc
{
  enum class ErrorKind
  {
    BadInput,      // the images cannot be registered as given
    BadParameter,  // a parameter or a configuration key is wrong
    BadRequest,    // a REST request is malformed or names unusable resources
    NotFound,      // the resource a REST URI names does not exist
    Device,        // the GPU is missing, busy, out of memory or failed
    Cancelled,     // the caller asked to stop
    Server,        // Orthanc refused a call of its API
    Internal
  };

  // "BadInput", "BadParameter", ... (the job content's "ErrorKind").
  inline const char* ToString(ErrorKind kind)
  {
    switch (kind)
    {
      case ErrorKind::BadInput:
        return "BadInput";
      case ErrorKind::BadParameter:
        return "BadParameter";
      case ErrorKind::BadRequest:
        return "BadRequest";
      case ErrorKind::NotFound:
        return "NotFound";
      case ErrorKind::Device:
        return "Device";
      case ErrorKind::Cancelled:
        return "Cancelled";
      case ErrorKind::Server:
        return "Server";
      default:
        return "Internal";
    }
  }

  class Exception : public std::runtime_error
  {
  public:
    Exception(ErrorKind kind, const std::string& message) :
      std::runtime_error(message),
      kind_(kind)
    {
    }

    ErrorKind GetKind() const
    {
      return kind_;
    }

  private:
    ErrorKind kind_;
  };
}
