// Who holds a running job's lease, and whether that holder can still renew it.
//
// An owner is "<host>:<pid>:<start>/<worker>": the process that took the job (host name, pid,
// and its start time in milliseconds, so a pid reused by a later process - pid 1 in every
// container - is not taken for the old one) and the worker thread's index.
#pragma once

#include <string>

namespace somaplan::server {

// "<host>:<pid>:<start>" of this process (the same answer on every call).
std::string this_process_owner();

// True when owner's process is certainly gone: it ran on this host and its pid is no longer
// running, or it is this pid under another start (this process replaced it). False when it may
// still be alive, or the owner is not in this form (another host, another program): such a
// lease is left until it expires.
bool lease_owner_gone(const std::string& owner);

}  // namespace somaplan::server
