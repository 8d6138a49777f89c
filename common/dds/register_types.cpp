// The generated *TypeObject.h has a global using-directive that clashes with Eigen: it lives alone here.
#include "common/dds/register_types.hpp"

#include "idl/hfcTypeObject.h"

namespace hfc::dds {

void register_type_objects() { registerhfcTypes(); }

}  // namespace hfc::dds
