#pragma once
// Where DDS Security's credentials of one participant are (tools/hfc_credentials.py writes this layout):
//   DIR/ca.pem, DIR/governance.p7s                      the swarm's CA and its signed governance
//   DIR/<participant>/{cert.pem,key.pem,permissions.p7s} the participant's identity and signed grants
// Path arithmetic only: the participants (common/dds/participant.cpp) and hfc_launch's check before it
// starts anything read the same files.
#include <array>
#include <string>

namespace hfc {

struct SecurityFiles {
  std::string ca, governance, cert, key, permissions;
  /// Every file, in the order above: pointers into this object, so not of a temporary (deleted below:
  /// `for (f : security_files(d, n).all())` would read freed strings).
  std::array<const std::string*, 5> all() const& { return {&ca, &governance, &cert, &key, &permissions}; }
  std::array<const std::string*, 5> all() const&& = delete;
};

/// The environment variable that names the credentials directory, over the scenario's dds.security.
inline constexpr const char* kSecurityEnv = "HFC_DDS_SECURITY";

/// The credentials directory in effect: `env` (the value of kSecurityEnv, may be null) when set and not
/// empty, else `configured` (dds.security).  Empty: no DDS Security.  The participants
/// (dds::security_dir) and hfc_launch's check before it starts anything decide by this one rule.
inline std::string security_dir(const char* env, const std::string& configured) {
  return env && *env ? std::string(env) : configured;
}

/// Participant `name`'s credential files in directory `dir`.
inline SecurityFiles security_files(const std::string& dir, const std::string& name) {
  const std::string d = dir.empty() || dir.back() == '/' ? dir : dir + "/";
  return {d + "ca.pem", d + "governance.p7s", d + name + "/cert.pem", d + name + "/key.pem", d + name + "/permissions.p7s"};
}

}  // namespace hfc
