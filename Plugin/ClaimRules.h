#pragma once
// Who runs a registration when several Orthanc servers share one index: the registry entry of
// a CBCT names the node that claimed it and until when its lease holds ("Node", "LeaseUntil",
// seconds since the epoch). The node renews the lease while its job runs; a live entry whose
// lease ran out belongs to a node that died (or lost the index) and is taken over by the next
// node that looks. Pure rules over the entries of one CBCT, applied by ResultRegistry inside a
// compare-and-swap of the CBCT's metadata, so that of two nodes deciding at once one wins.
// The nodes' clocks must agree to well within LeaseSeconds (NTP).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace disc
{
  struct RegistrationEntry;
  struct RegistrationKey;

  struct ClaimSettings
  {
    std::string node = "local";  // DISC.NodeId
    int leaseSeconds = 60;       // DISC.LeaseSeconds
  };

  // A live (queued or committing) entry whose lease ran out.
  bool LeaseExpired(const RegistrationEntry& entry, int64_t now);

  enum class ClaimAction
  {
    Answer,    // `index` answers the request (exactly once)
    New,       // a new entry
    TakeOver   // `index` is live but its node's lease ran out: this node runs it now
  };
  struct ClaimDecision
  {
    ClaimAction action = ClaimAction::New;
    size_t index = 0;
  };

  // The newest entry of `key` answers unless `force`: a committed one, a live one whose lease
  // holds (else it is taken over), a failed or cancelled one only an automatic request.
  ClaimDecision DecideClaim(const std::vector<RegistrationEntry>& entries, const RegistrationKey& key, bool automatic,
                            bool force, int64_t now);

  // The entry becomes this node's until now + lease seconds (its journal stays for the new
  // owner to clean up).
  void TakeLease(RegistrationEntry& entry, const ClaimSettings& settings, int64_t now);
}
