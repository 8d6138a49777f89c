#pragma once

namespace hfc::dds {

/// Registers the type objects fastddsgen generated for idl/hfc.idl (-typeobject).  Call once, before
/// any participant is created.
void register_type_objects();

}  // namespace hfc::dds
