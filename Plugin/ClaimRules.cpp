#include "ClaimRules.h"

#include "ResultRegistry.h"

namespace disc
{
  bool LeaseExpired(const RegistrationEntry& entry, int64_t now)
  {
    return entry.IsLive() && entry.leaseUntil <= now;
  }

  ClaimDecision DecideClaim(const std::vector<RegistrationEntry>& entries, const RegistrationKey& key, bool automatic,
                            bool force, int64_t now)
  {
    const RegistrationEntry* newest = nullptr;
    size_t index = 0;
    for (size_t n = 0; n < entries.size(); n++)
    {
      if (entries[n].key == key && (newest == nullptr || entries[n].sequence > newest->sequence))
      {
        newest = &entries[n];
        index = n;
      }
    }
    if (newest == nullptr || force)
    {
      return ClaimDecision{ClaimAction::New, 0};
    }
    if (newest->IsLive())
    {
      return ClaimDecision{LeaseExpired(*newest, now) ? ClaimAction::TakeOver : ClaimAction::Answer, index};
    }
    const bool answers = newest->state == EntryState::Committed ||
                         (automatic && (newest->state == EntryState::Failed || newest->state == EntryState::Cancelled));
    return ClaimDecision{answers ? ClaimAction::Answer : ClaimAction::New, index};
  }

  void TakeLease(RegistrationEntry& entry, const ClaimSettings& settings, int64_t now)
  {
    entry.node = settings.node;
    entry.leaseUntil = now + settings.leaseSeconds;
  }
}
