// Kept alone: the generated *TypeObject.h carries a global using-directive.
#include "idl/benchTypeObject.h"

namespace hfc::bench {
void register_bench_type_objects() { registerbenchTypes(); }
}  // namespace hfc::bench
