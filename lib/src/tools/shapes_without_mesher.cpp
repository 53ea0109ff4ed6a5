// Built instead of shapes_mesher.cpp when pcofm is configured with
// -DPCOFM_WITH_MESHER=OFF (scripts/demo.sh's first build): the generators keep
// their checks and their limb layout, and meshing the surface is a clear error.
#include "pcofm/error.h"
#include "tools/shapes_internal.h"

namespace pcofm::internal {

MirroredMesh MeshImplicitSurface(const ImplicitSurface& /*surface*/, int /*target_vertices*/,
                                 std::uint32_t /*seed*/) {
  throw Error("shape",
              "this build of pcofm has no mesher for generated shapes: configure with "
              "-DPCOFM_WITH_MESHER=ON (scripts/test.sh does)");
}

}  // namespace pcofm::internal
